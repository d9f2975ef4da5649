// Fuzz target: the experiment reader, parse stage only (strict JSON, then the experiment format).
// validateObjects() is left out on purpose: it loads plugins (dlopen) and creates and initializes
// models and filters, which would make every input cost milliseconds and fuzz the plugins rather
// than the reader; what it checks (plugin names, bodies, parameters) has its own tests.
#include <string>

#include <nlohmann/json.hpp>

#include "fuzz_targets.hpp"
#include "mbobs/error.hpp"
#include "mbobs/json_text.hpp"
#include "mbobs/runner/experiment.hpp"

namespace mbobs_fuzz {
namespace {

const std::string kJsonFile = "fuzz.json";

void requireExperiment(bool condition, const std::string& what) {
  if (!condition) throw Finding("experiment reader: " + what);
}

}  // namespace

Outcome experimentReader(std::string_view input) {
  using mbobs::runner::Experiment;
  Experiment experiment;
  try {
    const nlohmann::json document = mbobs::parseStrictJson(std::string(input), kJsonFile);
    experiment = mbobs::runner::parseExperiment(document, kJsonFile);
  } catch (const mbobs::InputError& e) {
    const std::string message = e.what();
    requireExperiment(message.rfind(kJsonFile + ": ", 0) == 0, "a refusal that does not start with the file: " + message);
    requireExperiment(isOneLine(message), "a refusal of more than one line or with a control byte: " + message);
    return Outcome::rejected;
  }

  requireExperiment(experiment.dt > 0.0 && experiment.duration >= experiment.dt * (1.0 - 1e-9), "dt or duration out of range");
  requireExperiment(experiment.steps() >= 1 && experiment.steps() <= 10'000'001, "steps() out of range");
  requireExperiment(!experiment.modelErrors.empty() && !experiment.sensorSets.empty() && !experiment.filters.empty(),
          "an empty list was accepted");
  for (const auto& set : experiment.sensorSets) requireExperiment(!set.sensors.empty(), "an empty sensor set was accepted");

  // The resolved experiment (written into every manifest, compared by merge) is a valid experiment
  // file that resolves to itself, also after being written as text.
  const nlohmann::json resolved = experiment.toJson();
  nlohmann::json again;
  try {
    again = mbobs::runner::parseExperiment(resolved, "resolved.json").toJson();
  } catch (const mbobs::InputError& e) {
    throw Finding(std::string("experiment reader: the resolved experiment is refused: ") + e.what());
  }
  requireExperiment(again == resolved, "the resolved experiment resolves to something else: " + resolved.dump() + " vs " +
                                 again.dump());
  const std::string text = resolved.dump(2);
  requireExperiment(mbobs::parseStrictJson(text, "resolved.json") == resolved,
          "the resolved experiment does not read back from its text");
  return Outcome::accepted;
}

}  // namespace mbobs_fuzz
