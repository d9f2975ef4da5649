#pragma once
// The fuzz targets: each takes one input (the bytes of a file) and feeds it to one reader of
// user input, exactly as a user's file would reach it, but from memory (no file is written and
// no plugin is loaded). A refusal must be an InputError with the message shape of
// docs/errors.md; anything else escaping (another exception, a crash, a sanitizer report) or a
// broken property of an accepted input (checked here) is a finding.
//
// Built three ways (tests/fuzz/link.cmake): into the Catch2 binary test_fuzz, which replays every
// input of corpus/ and regressions/ with its expected outcome; as plain programs fuzz_<target>
// that replay files or folders (any compiler, to reproduce a finding in an ordinary build); and,
// with -DMBOBS_FUZZ=ON and clang, as libFuzzer programs fuzz_<target>.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace mbobs_fuzz {

enum class Outcome { accepted, rejected };

/// A property of an accepted input that does not hold, or a refusal of the wrong shape.
class Finding : public std::logic_error {
public:
  using std::logic_error::logic_error;
};

using Target = Outcome (*)(std::string_view input);

/// True if `message` is one line with no control byte (docs/errors.md: every message is; a key
/// or name quoted from the input shows its control bytes as \xNN).
inline bool isOneLine(const std::string& message) {
  for (const char c : message)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) return false;
  return true;
}

/// The experiment reader: strict JSON (mbobs::parseStrictJson) then the experiment format
/// (runner::parseExperiment) — the stage of `mbobs validate` before any plugin is loaded.
/// For an accepted experiment: its resolved form (toJson) is itself a valid experiment that
/// resolves to the same, also through its text.
Outcome experimentReader(std::string_view input);

/// The CSV table reader (mbobs::parseCsvTable) with a log-like schema, strict and with extra
/// columns allowed, and with small limits. For an accepted table: at least one row, finite and
/// strictly increasing times, a finite number in every present cell, one-line messages.
Outcome csvTable(std::string_view input);

/// The command-line sensor spec parser (mbobs::parseSensorSpec). For an accepted spec: a plugin
/// name, an object of parameters with a non-empty "attach" that can be written as JSON.
Outcome sensorSpec(std::string_view input);

/// The planar model's mechanism-file reader (strict JSON, then models/planar's readMechanism;
/// not the assembly and its checks). For an accepted mechanism: one name per coordinate,
/// independent indices inside q, bodies of positive length, and its resolved form (toJson)
/// reads back to itself, also through its text.
Outcome mechanismReader(std::string_view input);
/// The time-series reader of model inputs (mbobs::TimeSeries::fromText) with the object form
/// of a foreign log (a time column, an origin, a renamed column and a null one), with the
/// default and small limits. For an accepted log: at least one row, finite and strictly
/// increasing model times, finite samples and slopes, the value at a row's time the row's,
/// interpolated values within their segment, end values held with slope 0, the null channel 0.
Outcome timeSeries(std::string_view input);
/// A results folder as `mbobs merge` reads it (runner::mergeShards on one shard): the input is
/// manifest.json, a line "=====", then results.json. For an accepted folder: every run in its
/// place of the grid, its files relative paths below runs/ or plots/ without "..", and each run
/// reads back (runFromJson) from what merge writes for it (runToJson).
Outcome resultsFolder(std::string_view input);

struct NamedTarget {
  const char* name;  ///< also the folder of its corpus and regressions
  Target run;
};

/// Every target, by name.
const std::vector<NamedTarget>& targets();
/// The target called `name`; throws std::invalid_argument if none is.
Target target(std::string_view name);

}  // namespace mbobs_fuzz
