#!/usr/bin/python3
"""Every shipped experiment (configs/*.json) is valid under `mbobs schema`, the JSON Schema of the
experiment format with the parameters every plugin declares, and every vehicle parameter file
(configs/vehicles/*.json, what a model entry's "parameters_file" names) under the vehicle
model's part of it; checked with a real validator (python3-jsonschema, draft-07). Files that are
not experiments nor plugin parameters are left out: configs/mechanisms (docs/mechanism-format.md,
read and checked by the planar plugin), configs/terrain (terrain objects of tests and docs),
configs/tuning (the filters' built-in tuning table, checked when the filters are built).
A schema that accepted anything would pass that, so it must also refuse planted mistakes.

    schema_test.py BUILD_DIR SOURCE_DIR
"""
import copy
import glob
import json
import os
import subprocess
import sys

import jsonschema


def main(build, source):
    mbobs = os.path.join(build, "bin", "mbobs")
    schema = json.loads(subprocess.run([mbobs, "schema"], check=True, capture_output=True, text=True).stdout)
    jsonschema.Draft7Validator.check_schema(schema)
    experiments = jsonschema.Draft7Validator(schema)
    vehicle = jsonschema.Draft7Validator({"$ref": "#/definitions/model/vehicle", "definitions": schema["definitions"]})
    failures = []

    def check(validator, path):
        with open(path) as f:
            document = json.load(f)
        for error in validator.iter_errors(document):
            failures.append("%s: /%s: %s" % (os.path.relpath(path, source),
                                             "/".join(str(p) for p in error.absolute_path), error.message))
        return document

    files = sorted(glob.glob(os.path.join(source, "configs", "*.json")))
    vehicles = sorted(glob.glob(os.path.join(source, "configs", "vehicles", "*.json")))
    if len(files) < 10 or not vehicles:
        failures.append("too few configs found under %s/configs" % source)
    for path in files:
        check(experiments, path)
    for path in vehicles:
        check(vehicle, path)

    # Planted mistakes, each of which the schema must refuse.
    with open(os.path.join(source, "configs", "comparison-fourbar.json")) as f:
        study = json.load(f)
    plants = {
        "a filter parameter's typo": lambda d: d["filters"][0].setdefault("parameters", {}).update(
            {"transition_noise_zpq": 1.0}),
        "a negative noise": lambda d: d["filters"][0].setdefault("parameters", {}).update(
            {"transition_noise_zpp": -1.0}),
        "a choice not offered": lambda d: d["filters"][0].setdefault("parameters", {}).update(
            {"update": "sequentail"}),
        "a sensor parameter's typo": lambda d: d["sensor_sets"][0]["sensors"][0].update({"sigmma": 0.1}),
        "a model parameter of the wrong type": lambda d: d["model"].setdefault("parameters", {}).update(
            {"gravity_m_s2": "down"}),
        "an unknown top-level key": lambda d: d.update({"durration": 1.0}),
    }
    for what, plant in plants.items():
        planted = copy.deepcopy(study)
        plant(planted)
        if experiments.is_valid(planted):
            failures.append("the schema accepts %s" % what)
    with open(vehicles[0]) as f:
        car = json.load(f)
    car["chassis_mass_kg"] = -1
    if vehicle.is_valid(car):
        failures.append("the schema accepts a vehicle of negative mass")

    for failure in failures:
        print(failure)
    print("%d experiments and %d vehicle files checked, %d planted mistakes refused" %
          (len(files), len(vehicles), len(plants) + 1 - sum("accepts" in f for f in failures)))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2]))
