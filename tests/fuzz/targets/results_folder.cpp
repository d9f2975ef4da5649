// Fuzz target: a results folder as `mbobs merge` reads it. The input is manifest.json, a line
// "=====", then results.json; both go through the strict JSON reader, then through the checks of
// merge (runner::mergeShards) as one shard folder. The files are never read or copied: what a
// path may name is checked on the text (relative, below runs/ or plots/, no "..").
#include <string>

#include <nlohmann/json.hpp>

#include "fuzz_targets.hpp"
#include "mbobs/error.hpp"
#include "mbobs/json_text.hpp"
#include "mbobs/runner/merge.hpp"
#include "mbobs/runner/results.hpp"

namespace mbobs_fuzz {
namespace {

const std::string kSeparator = "\n=====\n";

void requireMerged(bool condition, const std::string& what) {
  if (!condition) throw Finding("results folder: " + what);
}

/// A path the merge may copy: relative, below runs/ or plots/, without "." or ".." parts.
bool insideFolder(const std::string& path) {
  if (path.empty()) return true;
  if (path.rfind("runs/", 0) != 0 && path.rfind("plots/", 0) != 0) return false;
  std::size_t start = 0;
  while (start <= path.size()) {
    const std::size_t end = std::min(path.find('/', start), path.size());
    const std::string part = path.substr(start, end - start);
    if (part.empty() || part == "." || part == "..") return false;
    start = end + 1;
  }
  return true;
}

}  // namespace

Outcome resultsFolder(std::string_view input) {
  const std::size_t split = input.find(kSeparator);
  if (split == std::string_view::npos) return Outcome::rejected;  // not two documents
  mbobs::runner::MergedStudy merged;
  try {
    mbobs::runner::ShardDocuments shard;
    shard.name = "shard";
    shard.folder = "shard";
    shard.manifest = mbobs::parseStrictJson(input.substr(0, split), "shard/manifest.json");
    shard.results = mbobs::parseStrictJson(input.substr(split + kSeparator.size()), "shard/results.json");
    merged = mbobs::runner::mergeShards({shard});
  } catch (const mbobs::InputError& e) {
    const std::string message = e.what();
    requireMerged(message.rfind("shard/manifest.json", 0) == 0 || message.rfind("shard/results.json", 0) == 0 ||
                      message.rfind("merge: ", 0) == 0,
                  "a refusal that names neither file nor merge: " + message);
    requireMerged(isOneLine(message), "a refusal of more than one line or with a control byte: " + message);
    return Outcome::rejected;
  }

  // Accepted: one shard that is the whole grid, each run in its place, every file inside, and
  // each run reads back from what merge writes for it.
  requireMerged(merged.shards.size() == 1, "not one shard");
  for (std::size_t i = 0; i < merged.runs.size(); ++i) {
    const auto& run = merged.runs[i];
    requireMerged(run.spec.index == static_cast<int>(i), "run " + std::to_string(i) + " out of place");
    requireMerged(insideFolder(run.historyFile) && insideFolder(run.plotFile),
                  "a file outside the folder: '" + run.historyFile + "', '" + run.plotFile + "'");
    const nlohmann::json written = mbobs::runner::runToJson(run);
    nlohmann::json again;
    try {
      again = mbobs::runner::runToJson(mbobs::runner::runFromJson(written, "merged/results.json", "/runs/0"));
    } catch (const mbobs::InputError& e) {
      throw Finding(std::string("results folder: a merged run does not read back: ") + e.what());
    }
    requireMerged(again == written, "a merged run reads back as another: " + written.dump() + " vs " + again.dump());
  }
  return Outcome::accepted;
}

}  // namespace mbobs_fuzz
