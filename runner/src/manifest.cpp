#include "mbobs/runner/manifest.hpp"

#include <cstdio>
#include <ctime>
#include <fstream>
#include <thread>

#include <Eigen/Core>
#include <unistd.h>

#ifndef MBOBS_RUNNER_BUILD_TYPE
#define MBOBS_RUNNER_BUILD_TYPE "unknown"
#endif
#ifndef MBOBS_RUNNER_CXX_FLAGS
#define MBOBS_RUNNER_CXX_FLAGS "unknown"
#endif
#ifndef MBOBS_RUNNER_SOURCE_DIR
#define MBOBS_RUNNER_SOURCE_DIR ""
#endif
#ifndef MBOBS_RUNNER_CONFIGURE_COMMIT
#define MBOBS_RUNNER_CONFIGURE_COMMIT "unknown"
#endif
#ifndef MBOBS_RUNNER_VERSION
#define MBOBS_RUNNER_VERSION "unknown"
#endif

namespace mbobs::runner {
namespace {

using nlohmann::json;

/// The first line a shell command prints, or "" if it fails.
std::string firstLine(const std::string& command, bool* ok) {
  std::FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) {
    *ok = false;
    return "";
  }
  std::string out;
  char buffer[256];
  while (std::fgets(buffer, sizeof buffer, pipe) != nullptr) out += buffer;
  *ok = ::pclose(pipe) == 0;
  const auto end = out.find('\n');
  return end == std::string::npos ? out : out.substr(0, end);
}

std::string shellQuoted(const std::string& text) {
  std::string out = "'";
  for (const char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

}  // namespace

std::string cpuModel() {
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) {
        std::string model = line.substr(colon + 1);
        const auto first = model.find_first_not_of(" \t");
        return first == std::string::npos ? "unknown" : model.substr(first);
      }
    }
  return "unknown";
}

std::string utcNow() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  ::gmtime_r(&now, &utc);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return buffer;
}

json gitCommit() {
  const std::string source = MBOBS_RUNNER_SOURCE_DIR;
  if (!source.empty()) {
    bool ok = false;
    const std::string git = "git -C " + shellQuoted(source);
    const std::string commit = firstLine(git + " rev-parse HEAD 2>/dev/null", &ok);
    if (ok && commit.size() == 40) {
      bool statusOk = false;
      const std::string changes =
          firstLine(git + " status --porcelain --untracked-files=no 2>/dev/null | head -n 1", &statusOk);
      return {{"commit", commit},
              {"dirty", statusOk ? json(!changes.empty()) : json(nullptr)},
              {"how", "git rev-parse HEAD in " + source + " at run time"},
              {"configure_time_commit", MBOBS_RUNNER_CONFIGURE_COMMIT}};
    }
  }
  const std::string configured = MBOBS_RUNNER_CONFIGURE_COMMIT;
  if (configured != "unknown")
    return {{"commit", configured}, {"dirty", nullptr}, {"how", "git rev-parse HEAD at configure time"}};
  return {{"commit", "unknown"}, {"dirty", nullptr}, {"how", "no git repository found"}};
}

json buildManifest(const ManifestInput& in) {
  const Experiment& e = *in.experiment;
  json seeds = json::array();
  for (int r = 0; r < e.repetitions && r < 1000; ++r)
    seeds.push_back({{"repetition", r}, {"seed", repetitionSeed(e.seed, r)}});
  char hostname[256] = "unknown";
  ::gethostname(hostname, sizeof hostname - 1);
  json out;
  out["mbobs_version"] = MBOBS_RUNNER_VERSION;
  out["command"] = in.command;
  out["experiment_file"] = e.file;
  out["experiment"] = e.toJson();
  out["reference_tuning"] = in.referenceTuning;
  out["seeds"] = {{"experiment_seed", e.seed},
                  {"rule", "seed of repetition r = SplitMix64(SplitMix64(seed) + r); the same for every "
                           "filter, sensor set and model error"},
                  {"repetitions", seeds}};
  out["shard"] = in.shard.whole() ? json(nullptr) : json{{"index", in.shard.index}, {"count", in.shard.count}};
  out["grid_runs"] = in.gridRuns;
  out["runs_here"] = in.runsHere;
  out["complete"] = in.complete;
  out["git"] = gitCommit();
  out["build"] = {{"compiler", std::string("g++ ") + __VERSION__},
                  {"build_type", MBOBS_RUNNER_BUILD_TYPE},
                  {"flags", MBOBS_RUNNER_CXX_FLAGS},
                  {"cxx_standard", static_cast<long>(__cplusplus)},
                  {"eigen", std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) + "." +
                                std::to_string(EIGEN_MINOR_VERSION)},
                  {"nlohmann_json", std::to_string(NLOHMANN_JSON_VERSION_MAJOR) + "." +
                                        std::to_string(NLOHMANN_JSON_VERSION_MINOR) + "." +
                                        std::to_string(NLOHMANN_JSON_VERSION_PATCH)}};
  out["host"] = {{"cpu", cpuModel()},
                 {"logical_cpus", std::thread::hardware_concurrency()},
                 {"hostname", hostname}};
  out["execution"] = {{"jobs", in.jobs},
                      {"timing", in.timing},
                      {"timing_repetitions", e.timingRepetitions},
                      {"wall_seconds", in.wallSeconds},
                      {"started_utc", in.startedUtc},
                      {"finished_utc", utcNow()}};
  out["plugins"] = in.objects != nullptr ? in.objects->plugins : json::array();
  out["filters_resolved"] = in.objects != nullptr ? in.objects->resolvedFilters : json::array();
  return out;
}

}  // namespace mbobs::runner
