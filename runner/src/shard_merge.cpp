// The checks of `mbobs merge` on the documents of the shard folders, apart from reading the
// files (merge.hpp): also what the fuzz target for results folders runs (tests/fuzz/).
#include <algorithm>
#include <map>

#include "json_values.hpp"
#include "mbobs/error.hpp"
#include "mbobs/runner/merge.hpp"
#include "mbobs/runner/results.hpp"

namespace mbobs::runner {
namespace {

using nlohmann::json;

/// The shard of a results.json: null (a whole study) or {"index": K, "count": N}, 1 <= K <= N.
Shard readShardKey(const json& results, const Where& root) {
  const json* s = find(results, "shard");
  Shard shard;
  if (s == nullptr || s->is_null()) return shard;
  const Where at = root.child("shard");
  requireObject(*s, at, "null or an object {\"index\": K, \"count\": N}");
  shard.count = static_cast<int>(readInteger(require(*s, at, "count", "the number of shards"), at.child("count"), 1,
                                             kMaxShards, "an integer from 1 to " + std::to_string(kMaxShards)));
  shard.index = static_cast<int>(readInteger(require(*s, at, "index", "the shard's index"), at.child("index"), 1,
                                             shard.count, "an integer from 1 to count = " + std::to_string(shard.count)));
  return shard;
}

/// The manifest's fields that merge reads besides the experiment, with their types.
void checkManifest(const json& manifest, const Where& root) {
  requireObject(manifest, root, "an object (the manifest mbobs run writes)");
  requireObject(require(manifest, root, "experiment", "the resolved experiment"), root.child("experiment"),
                "the resolved experiment (an object)");
  optionalBoolean(manifest, root, "reference_tuning", false);
  for (const char* key : {"execution", "host"}) {
    const json* section = find(manifest, key);
    if (section == nullptr) continue;
    requireObject(*section, root.child(key), "an object");
    optionalString(*section, root.child(key), key == std::string("host") ? "cpu" : "timing");
  }
}

/// "2/5, 4/5" of the shards of 1..count not in `seen`, the first ten and how many more.
std::string missingShards(const std::map<int, std::string>& seen, int count) {
  const std::size_t absent = static_cast<std::size_t>(count) - seen.size();
  std::string list;
  std::size_t listed = 0;
  for (int k = 1; k <= count && listed < 10; ++k)
    if (!seen.count(k)) {
      list += (listed++ == 0 ? "" : ", ") + std::to_string(k) + "/" + std::to_string(count);
    }
  if (absent > listed) list += " and " + std::to_string(absent - listed) + " more";
  return list;
}

/// What the shards read so far agree on: the experiment, the shard count, the indices taken.
struct ShardAgreement {
  const json* experiment = nullptr;
  std::map<int, std::string> seen;  // shard index → folder
  int count = 0;
  std::string first;  // the first folder's name, for the messages
};

/// One shard folder read and checked against the others (`agreed`); the first sets the experiment.
ShardFolder readShardFolder(const ShardDocuments& d, bool several, ShardAgreement& agreed, MergedStudy& merged) {
  const Where manifestAt{(d.folder / "manifest.json").string(), ""};
  const Where resultsAt{(d.folder / "results.json").string(), ""};
  checkManifest(d.manifest, manifestAt);
  requireObject(d.results, resultsAt, "an object (the results mbobs run writes)");
  const json& runs = requireArray(require(d.results, resultsAt, "runs", "the runs"), resultsAt.child("runs"),
                                  "an array of runs", false);
  ShardFolder shard;
  shard.folder = d.folder;
  shard.manifest = d.manifest;
  const bool referenceTuning = optionalBoolean(d.manifest, manifestAt, "reference_tuning", false);
  if (agreed.experiment == nullptr) {
    agreed.experiment = &d.manifest["experiment"];
    merged.experiment = parseExperiment(*agreed.experiment, manifestAt.file + " (resolved experiment)");
    merged.referenceTuning = referenceTuning;
  } else {
    if (d.manifest["experiment"] != *agreed.experiment)
      throw InputError("merge: '" + d.name + "' is not a shard of the same experiment as '" + agreed.first +
                       "' (their resolved experiments in manifest.json differ)");
    if (referenceTuning != merged.referenceTuning)
      throw InputError("merge: '" + d.name + "' was run " + (merged.referenceTuning ? "without" : "with") +
                       " --reference-tuning, unlike '" + agreed.first + "'");
  }
  if (!readBoolean(require(d.results, resultsAt, "complete", "true or false"), resultsAt.child("complete")))
    throw InputError("merge: '" + d.name + "' is incomplete (that run was interrupted); run its shard again");
  shard.shard = readShardKey(d.results, resultsAt);
  if (shard.shard.whole() && several)
    throw InputError("merge: '" + d.name + "' holds a whole study, not a shard (run with --shard K/N)");
  if (agreed.count == 0) agreed.count = shard.shard.count;
  if (shard.shard.count != agreed.count)
    throw InputError("merge: '" + d.name + "' is shard " + shard.shard.text() + ", the others are of " +
                     std::to_string(agreed.count));
  if (agreed.seen.count(shard.shard.index))
    throw InputError("merge: '" + d.name + "' and '" + agreed.seen[shard.shard.index] + "' are both shard " +
                     shard.shard.text());
  agreed.seen[shard.shard.index] = d.name;
  for (std::size_t i = 0; i < runs.size(); ++i)
    shard.runs.push_back(runFromJson(runs[i], resultsAt.file, "/runs/" + std::to_string(i)));
  return shard;
}

/// Every run of the shards at its place in the experiment's grid, each exactly once.
void placeRuns(MergedStudy& merged) {
  const auto grid = expandGrid(merged.experiment);
  std::vector<bool> have(grid.size(), false);
  merged.runs.resize(grid.size());
  bool parallel = false;
  for (const auto& shard : merged.shards) {
    if (shard.manifest.contains("execution") && shard.manifest["execution"].value("timing", "") == "parallel")
      parallel = true;
    for (const auto& run : shard.runs) {
      const int index = run.spec.index;
      const std::string where = (shard.folder / "results.json").string() + ": run " + std::to_string(index);
      if (index < 0 || static_cast<std::size_t>(index) >= grid.size() || !shard.shard.contains(index))
        throw InputError("merge: " + where + " does not belong to shard " + shard.shard.text());
      if (have[static_cast<std::size_t>(index)]) throw InputError("merge: " + where + " appears twice");
      const RunSpec& spec = grid[static_cast<std::size_t>(index)];
      const auto& e = merged.experiment;
      if (run.sensorSet != e.sensorSets[static_cast<std::size_t>(spec.sensorSet)].name ||
          run.filter != e.filters[static_cast<std::size_t>(spec.filter)].name ||
          run.modelError != e.modelErrors[static_cast<std::size_t>(spec.modelError)].name ||
          run.spec.repetition != spec.repetition || run.spec.seed != spec.seed)
        throw InputError("merge: " + where + " does not match the experiment's grid");
      RunResult placed = run;
      placed.spec = spec;
      merged.runs[static_cast<std::size_t>(index)] = std::move(placed);
      have[static_cast<std::size_t>(index)] = true;
    }
  }
  for (std::size_t i = 0; i < have.size(); ++i)
    if (!have[i]) throw InputError("merge: run " + std::to_string(i) + " of the grid is in no shard");
  merged.timing = parallel ? "parallel" : "sequential";
}

}  // namespace

MergedStudy mergeShards(const std::vector<ShardDocuments>& documents) {
  if (documents.empty()) throw InputError("merge: give the shard folders to merge");
  MergedStudy merged;
  ShardAgreement agreed;
  agreed.first = documents.front().name;
  for (const auto& d : documents) merged.shards.push_back(readShardFolder(d, documents.size() > 1, agreed, merged));
  const int count = agreed.count;
  if (agreed.seen.size() < static_cast<std::size_t>(count))
    throw InputError("merge: shard" + std::string(count - agreed.seen.size() > 1 ? "s " : " ") +
                     missingShards(agreed.seen, count) + " missing");
  std::sort(merged.shards.begin(), merged.shards.end(),
            [](const ShardFolder& a, const ShardFolder& b) { return a.shard.index < b.shard.index; });
  placeRuns(merged);
  return merged;
}

}  // namespace mbobs::runner
