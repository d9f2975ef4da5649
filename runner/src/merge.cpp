#include "mbobs/runner/merge.hpp"

#include <algorithm>
#include <map>

#include "mbobs/error.hpp"
#include "mbobs/json_text.hpp"
#include "mbobs/runner/manifest.hpp"
#include "mbobs/runner/results.hpp"

namespace mbobs::runner {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

}  // namespace

MergedStudy readShards(const std::vector<std::string>& folders) {
  if (folders.empty()) throw InputError("merge: give the shard folders to merge");
  MergedStudy merged;
  json experiment;
  std::map<int, std::string> seen;  // shard index → folder
  int count = 0;
  for (const auto& name : folders) {
    const fs::path folder(name);
    std::error_code ec;
    if (!fs::is_directory(folder, ec)) throw InputError("merge: '" + name + "' is not a folder");
    ShardFolder shard;
    shard.folder = folder;
    const std::string manifestPath = (folder / "manifest.json").string();
    const std::string resultsPath = (folder / "results.json").string();
    if (!fs::exists(manifestPath, ec) || !fs::exists(resultsPath, ec))
      throw InputError("merge: '" + name + "' holds no manifest.json and results.json (not a results folder of mbobs run)");
    shard.manifest = readStrictJsonFile(manifestPath);
    const json results = readStrictJsonFile(resultsPath);
    if (!shard.manifest.contains("experiment") || !results.contains("runs") || !results["runs"].is_array())
      throw InputError("merge: '" + name + "': manifest.json or results.json is not what mbobs run writes");
    if (experiment.is_null()) {
      experiment = shard.manifest["experiment"];
      merged.experiment = parseExperiment(experiment, manifestPath + " (resolved experiment)");
      merged.referenceTuning = shard.manifest.value("reference_tuning", false);
    } else {
      if (shard.manifest["experiment"] != experiment)
        throw InputError("merge: '" + name + "' is not a shard of the same experiment as '" + folders.front() +
                         "' (their resolved experiments in manifest.json differ)");
      if (shard.manifest.value("reference_tuning", false) != merged.referenceTuning)
        throw InputError("merge: '" + name + "' was run " +
                         (merged.referenceTuning ? "without" : "with") + " --reference-tuning, unlike '" +
                         folders.front() + "'");
    }
    if (!results.value("complete", false))
      throw InputError("merge: '" + name + "' is incomplete (that run was interrupted); run its shard again");
    const json& s = results["shard"];
    if (s.is_null()) {
      if (folders.size() > 1)
        throw InputError("merge: '" + name + "' holds a whole study, not a shard (run with --shard K/N)");
    } else {
      shard.shard.index = s.value("index", 0);
      shard.shard.count = s.value("count", 0);
    }
    if (count == 0) count = shard.shard.count;
    if (shard.shard.count != count)
      throw InputError("merge: '" + name + "' is shard " + shard.shard.text() + ", the others are of " +
                       std::to_string(count));
    if (seen.count(shard.shard.index))
      throw InputError("merge: '" + name + "' and '" + seen[shard.shard.index] + "' are both shard " +
                       shard.shard.text());
    seen[shard.shard.index] = name;
    for (std::size_t i = 0; i < results["runs"].size(); ++i)
      shard.runs.push_back(runFromJson(results["runs"][i], resultsPath + ": /runs/" + std::to_string(i)));
    merged.shards.push_back(std::move(shard));
  }
  std::string missing;
  for (int k = 1; k <= count; ++k)
    if (!seen.count(k)) missing += (missing.empty() ? "" : ", ") + std::to_string(k) + "/" + std::to_string(count);
  if (!missing.empty()) throw InputError("merge: shard" + std::string(missing.find(',') != std::string::npos ? "s " : " ") +
                                         missing + " missing");
  std::sort(merged.shards.begin(), merged.shards.end(),
            [](const ShardFolder& a, const ShardFolder& b) { return a.shard.index < b.shard.index; });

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
  return merged;
}

void copyRunFiles(const MergedStudy& study, const OutputFolder& folder) {
  for (const auto& shard : study.shards)
    for (const auto& run : shard.runs)
      for (const auto* file : {&run.historyFile, &run.plotFile}) {
        if (file->empty()) continue;
        const fs::path from = shard.folder / *file;
        const fs::path to = folder.staging() / *file;
        std::error_code ec;
        fs::create_directories(to.parent_path(), ec);
        fs::copy_file(from, to, fs::copy_options::overwrite_existing, ec);
        if (ec) throw InputError("merge: cannot copy '" + from.string() + "': " + ec.message());
      }
}

json mergedManifest(const MergedStudy& study, const std::vector<std::string>& command) {
  json out = study.shards.front().manifest;
  out["command"] = command;
  out["shard"] = nullptr;
  out["runs_here"] = study.runs.size();
  out["complete"] = true;
  json from = json::array();
  for (const auto& shard : study.shards) {
    json entry = {{"folder", fs::absolute(shard.folder).lexically_normal().string()}, {"shard", shard.shard.text()}};
    for (const char* key : {"git", "build", "host", "execution", "command"})
      if (shard.manifest.contains(key)) entry[key] = shard.manifest[key];
    from.push_back(entry);
  }
  out["merged_from"] = from;
  out["git"] = gitCommit();
  out["execution"] = {{"merged", true},
                      {"timing", study.timing},
                      {"shards", study.shards.size()},
                      {"finished_utc", utcNow()}};
  return out;
}

}  // namespace mbobs::runner
