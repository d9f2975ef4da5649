// Fuzz target: a mechanism file of the planar model (docs/mechanism-format.md), read as a
// mechanism (models/planar/mechanism_reader.cpp) but not assembled (the fuzz build links the
// readers only, not the engine that checks mobility and convergence).
#include <string>

#include <nlohmann/json.hpp>

#include "fuzz_targets.hpp"
#include "mbobs/error.hpp"
#include "mbobs/json_text.hpp"
#include "mechanism.hpp"

namespace mbobs_fuzz {
namespace {

constexpr const char* kFile = "fuzz-mechanism.json";

void requireMechanism(bool condition, const std::string& what) {
  if (!condition) throw Finding("mechanism reader: " + what);
}

}  // namespace

Outcome mechanismReader(std::string_view input) {
  mbobs::models::planar::Mechanism mechanism;
  try {
    mechanism = mbobs::models::planar::readMechanism(mbobs::parseStrictJson(input, kFile), kFile);
  } catch (const mbobs::InputError& e) {
    const std::string message = e.what();
    requireMechanism(message.rfind(std::string(kFile) + ": ", 0) == 0, "a refusal that does not name the file: " + message);
    requireMechanism(isOneLine(message), "a refusal of more than one line or with a control byte: " + message);
    return Outcome::rejected;
  }
  const int n = mechanism.coordinateCount();
  requireMechanism(n >= 2 && static_cast<int>(mechanism.coordinateNames().size()) == n, "coordinate names that are not one per coordinate");
  for (int q : mechanism.independent) requireMechanism(q >= 0 && q < n, "an independent index outside q");
  for (const auto& b : mechanism.bodies) requireMechanism(b.length() > 0.0, "a body of length " + std::to_string(b.length()));
  // The resolved form is itself a mechanism file that reads back to the same, also as text.
  const nlohmann::json resolved = mechanism.toJson();
  const auto again = mbobs::models::planar::readMechanism(mbobs::parseStrictJson(resolved.dump(), kFile), kFile);
  requireMechanism(again.toJson() == resolved, "the resolved mechanism does not read back to itself");
  return Outcome::accepted;
}

}  // namespace mbobs_fuzz
