#!/usr/bin/python3
"""docs/filters.md documents every parameter each filter plugin declares, and no parameter that
none declares: the keys of `mbobs schema` (what the plugins declare, the table `mbobs plugins
--describe` prints) against the section of each filter ("## NAME — ..." or "## A and B — ...").
A section documents the keys in the first cell of its table rows (`key`, or `a`, `b` in one
cell), a row "NoiseParameters keys" (the six noise keys), and a sentence "Keys: OTHER's" (every
key of OTHER's section) or "Keys: OTHER's but `a`, `b`" (less those). So a key added to a
filter without its row, or a row left after its key was removed, fails here. A check that
found nothing would pass that, so it must also fail a planted gap.

    filter_docs_test.py BUILD_DIR SOURCE_DIR
"""
import json
import os
import re
import subprocess
import sys

NOISE_KEYS = {"init_var_z", "init_var_zp", "init_var_zpp",
              "transition_noise_z", "transition_noise_zp", "transition_noise_zpp"}
HEADING = re.compile(r"^## (\S+)(?: and (\S+))? — ", re.M)
INHERITS = re.compile(r"Keys: (\w+)'s(?: but ((?:`\w+`(?:, )?)+))?")


def sections(text):
    """{filter name: (own keys, [(base, excluded keys)])} of every "## NAME — " section."""
    heads = list(HEADING.finditer(text))
    out = {}
    for i, head in enumerate(heads):
        body = text[head.start():heads[i + 1].start() if i + 1 < len(heads) else len(text)]
        keys, bases = set(), []
        for line in body.splitlines():
            if line.startswith("| NoiseParameters keys"):
                keys |= NOISE_KEYS
            elif line.startswith("| `"):
                keys |= set(re.findall(r"`(\w+)`", line.split("|")[1]))
        for m in INHERITS.finditer(body.replace("\n", " ")):
            bases.append((m.group(1), set(re.findall(r"`(\w+)`", m.group(2) or ""))))
        for name in filter(None, head.groups()):
            out[name] = (keys, bases)
    return out


def documented(name, table, seen=()):
    if name in seen or name not in table:
        return set()
    keys, bases = table[name]
    out = set(keys)
    for base, excluded in bases:
        out |= documented(base, table, seen + (name,)) - excluded
    return out


def check(declared, table):
    failures = []
    for name, keys in sorted(declared.items()):
        if name not in table:
            failures.append("%s: no section '## %s — ...' in docs/filters.md" % (name, name))
            continue
        docs = documented(name, table)
        for key in sorted(keys - docs):
            failures.append("%s: parameter '%s' is declared but not documented" % (name, key))
        for key in sorted(docs - keys):
            failures.append("%s: parameter '%s' is documented but not declared" % (name, key))
    return failures


def main(build, source):
    mbobs = os.path.join(build, "bin", "mbobs")
    schema = json.loads(subprocess.run([mbobs, "schema"], check=True, capture_output=True, text=True).stdout)
    declared = {name: set(d["properties"]) for name, d in schema["definitions"]["filter"].items()}
    with open(os.path.join(source, "docs", "filters.md"), encoding="utf-8") as f:
        table = sections(f.read())
    failures = check(declared, table)
    planted = dict(declared)
    planted["UKF"] = declared["UKF"] | {"planted_key"}
    if not any("planted_key" in f for f in check(planted, table)):
        failures.append("a declared key missing from the docs was not found")
    for failure in failures:
        print(failure)
    print("%d filters checked, %d keys" % (len(declared), sum(len(k) for k in declared.values())))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2]))
