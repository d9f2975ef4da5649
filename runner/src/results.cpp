#include "mbobs/runner/results.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "json_values.hpp"
#include "mbobs/error.hpp"

namespace mbobs::runner {
namespace {

using nlohmann::json;

json optionalNumber(const std::optional<double>& x) {
  return x && std::isfinite(*x) ? json(*x) : json(nullptr);
}

/// A number, or null if it is not finite (JSON has no NaN or infinity).
json finite(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }

json finiteArray(const std::vector<double>& xs) {
  json out = json::array();
  for (const double x : xs) out.push_back(finite(x));
  return out;
}

json figuresToJson(const std::optional<DofFigures>& f, const std::vector<std::string>& dofs) {
  if (!f) return nullptr;
  return {{"position", finite(f->position)},
          {"velocity", finite(f->velocity)},
          {"acceleration", finite(f->acceleration)},
          {"position_per_dof", finiteArray(f->positionPerDof)},
          {"velocity_per_dof", finiteArray(f->velocityPerDof)},
          {"acceleration_per_dof", finiteArray(f->accelerationPerDof)},
          {"dofs", dofs}};
}

constexpr long long kMaxCount = std::numeric_limits<long long>::max();
constexpr long long kMaxIndex = std::numeric_limits<int>::max();

const json& member(const json& object, const Where& where, const char* key) {
  requireObject(object, where, "an object");
  return require(object, where, key, "the key mbobs run writes");
}

/// A number or null (null reads as absent).
std::optional<double> readOptionalNumber(const json& object, const Where& where, const char* key) {
  const json& v = member(object, where, key);
  if (v.is_null()) return std::nullopt;
  return readNumber(v, where.child(key), "a number or null");
}

/// A number written by finite(): null reads as NaN.
double numberOrNan(const json& object, const Where& where, const char* key) {
  return readOptionalNumber(object, where, key).value_or(std::nan(""));
}

std::vector<double> numbersOrNan(const json& object, const Where& where, const char* key) {
  const Where at = where.child(key);
  const json& v = requireArray(member(object, where, key), at, "an array of numbers or null", false);
  std::vector<double> out;
  for (std::size_t i = 0; i < v.size(); ++i)
    out.push_back(v[i].is_null() ? std::nan("") : readNumber(v[i], at.child(i), "a number or null"));
  return out;
}

long long readCount(const json& object, const Where& where, const char* key) {
  return readInteger(member(object, where, key), where.child(key), 0, kMaxCount, "a non-negative integer");
}

std::string readText(const json& object, const Where& where, const char* key) {
  return readString(member(object, where, key), where.child(key), true);
}

std::optional<DofFigures> figuresFromJson(const json& run, const Where& parent, const char* key,
                                          std::vector<std::string>* dofs) {
  const json& v = member(run, parent, key);
  if (v.is_null()) return std::nullopt;
  const Where where = parent.child(key);
  DofFigures f;
  f.position = numberOrNan(v, where, "position");
  f.velocity = numberOrNan(v, where, "velocity");
  f.acceleration = numberOrNan(v, where, "acceleration");
  f.positionPerDof = numbersOrNan(v, where, "position_per_dof");
  f.velocityPerDof = numbersOrNan(v, where, "velocity_per_dof");
  f.accelerationPerDof = numbersOrNan(v, where, "acceleration_per_dof");
  if (dofs != nullptr) {
    const Where at = where.child("dofs");
    const json& names = requireArray(member(v, where, "dofs"), at, "an array of DOF names", false);
    for (std::size_t i = 0; i < names.size(); ++i) dofs->push_back(readString(names[i], at.child(i)));
  }
  return f;
}

/// The figure a run of this status does not have must be null (a diverged run's RMSE is
/// rmse_until_divergence, never rmse).
void requireNull(const json& run, const Where& where, const char* key, const std::string& status) {
  const json& v = member(run, where, key);
  if (!v.is_null()) where.child(key).fail("expected null for a run of status \"" + status + "\", got " + describe(v));
}

/// A file a results folder names: a relative path below `folder` (runs/ or plots/), without
/// "." or ".." components or control bytes, so that nothing read from a results folder can
/// name a file outside it (the copy also checks where symbolic links lead).
std::string relativeFile(const json& value, const Where& where, const std::string& folder) {
  if (value.is_null()) return "";
  const std::string expected = "null or a relative path under " + folder + "/ (no '..', not absolute)";
  if (!value.is_string()) where.fail("expected " + expected + ", got " + describe(value));
  const std::string path = value.get<std::string>();
  bool clean = path.rfind(folder + "/", 0) == 0 && path.size() > folder.size() + 1;
  for (const char c : path) clean = clean && static_cast<unsigned char>(c) >= 0x20 && c != 0x7f && c != '\\';
  std::size_t start = 0;
  while (clean && start <= path.size()) {
    const std::size_t end = std::min(path.find('/', start), path.size());
    const std::string part = path.substr(start, end - start);
    clean = !part.empty() && part != "." && part != "..";
    start = end + 1;
  }
  if (!clean) where.fail("expected " + expected + ", got " + describe(value));
  return path;
}

std::string csvField(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::string number(double x) {
  if (!std::isfinite(x)) return "";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", x);
  return buffer;
}

std::string number(const std::optional<double>& x) { return x ? number(*x) : std::string(); }

}  // namespace

const char* toString(RunStatus status) {
  switch (status) {
    case RunStatus::ok: return "ok";
    case RunStatus::diverged: return "diverged";
    case RunStatus::failed: return "failed";
  }
  return "failed";
}

RunStatus parseRunStatus(const std::string& text) {
  if (text == "ok") return RunStatus::ok;
  if (text == "diverged") return RunStatus::diverged;
  if (text == "failed") return RunStatus::failed;
  throw InputError("unknown run status '" + text + "' (expected ok, diverged or failed)");
}

json runToJson(const RunResult& r) {
  json run;
  run["index"] = r.spec.index;
  run["model"] = r.model;
  run["sensor_set"] = r.sensorSet;
  run["filter"] = r.filter;
  run["filter_plugin"] = r.filterPlugin;
  run["tuning"] = r.tuned ? "override" : "base";
  run["model_error"] = r.modelError;
  run["repetition"] = r.spec.repetition;
  run["seed"] = r.spec.seed;
  run["dt"] = r.dt;
  run["steps"] = r.steps;
  // Only a run that reached the end has an RMSE: a diverged run's figures cover fewer steps
  // and sort as if it had done well, so they go under a name of their own.
  const bool diverged = r.status == RunStatus::diverged;
  run["rmse"] = diverged ? json(nullptr) : figuresToJson(r.rmse, r.dofNames);
  run["rmse_until_divergence"] = diverged ? figuresToJson(r.rmse, r.dofNames) : json(nullptr);
  run["uncorrected_rmse"] = figuresToJson(r.uncorrectedRmse, r.dofNames);
  run["cost"] = {{"us_per_step", optionalNumber(r.usPerStep)},
                 {"real_time_factor", optionalNumber(r.realTimeFactor)},
                 {"timing_repetitions", r.timingRepetitions},
                 {"concurrent", r.timedConcurrently}};
  run["consistency"] = {{"nees_mean", optionalNumber(r.neesMean)},
                        {"nees_dimension", r.neesDimension},
                        {"nis_mean", optionalNumber(r.nisMean)},
                        {"nis_channels", r.nisChannels}};
  run["health"] = {{"updates", r.health.updates},
                   {"skipped_non_finite", r.health.skippedNonFinite},
                   {"not_positive_definite", r.health.notPositiveDefinite},
                   {"non_converged_iterations", r.health.nonConvergedIterations},
                   {"gated", r.health.gated}};
  if (!r.outputNames.empty()) {
    json outputs = nullptr;
    if (r.status != RunStatus::failed && r.outputsRmse.size() == r.outputNames.size()) {
      outputs = json::object();
      for (std::size_t j = 0; j < r.outputNames.size(); ++j)
        outputs[r.outputNames[j]] = {{"filter", finite(r.outputsRmse[j])},
                                     {"uncorrected", finite(r.outputsUncorrectedRmse[j])}};
    }
    run["outputs_rmse"] = diverged ? json(nullptr) : outputs;
    run["outputs_rmse_until_divergence"] = diverged ? outputs : json(nullptr);
  }
  run["status"] = toString(r.status);
  run["diverged_at_step"] = r.divergedAtStep >= 0 ? json(r.divergedAtStep) : json(nullptr);
  run["message"] = r.message;
  run["files"] = {{"history", r.historyFile.empty() ? json(nullptr) : json(r.historyFile)},
                  {"plot", r.plotFile.empty() ? json(nullptr) : json(r.plotFile)}};
  return run;
}

namespace {

/// "cost": µs per step, real-time factor, repetitions, concurrency.
void readRunCost(const json& run, const Where& where, RunResult& r) {
  const Where costAt = where.child("cost");
  const json& cost = member(run, where, "cost");
  r.usPerStep = readOptionalNumber(cost, costAt, "us_per_step");
  r.realTimeFactor = readOptionalNumber(cost, costAt, "real_time_factor");
  r.timingRepetitions = static_cast<int>(readInteger(member(cost, costAt, "timing_repetitions"),
                                                     costAt.child("timing_repetitions"), 0, kMaxIndex,
                                                     "a non-negative integer"));
  r.timedConcurrently = readBoolean(member(cost, costAt, "concurrent"), costAt.child("concurrent"));
}

/// "consistency": NEES and NIS.
void readRunConsistency(const json& run, const Where& where, RunResult& r) {
  const Where consistencyAt = where.child("consistency");
  const json& consistency = member(run, where, "consistency");
  r.neesMean = readOptionalNumber(consistency, consistencyAt, "nees_mean");
  r.neesDimension = static_cast<int>(readInteger(member(consistency, consistencyAt, "nees_dimension"),
                                                 consistencyAt.child("nees_dimension"), 0, kMaxIndex,
                                                 "a non-negative integer"));
  r.nisMean = readOptionalNumber(consistency, consistencyAt, "nis_mean");
  if (find(consistency, "nis_channels") != nullptr)
    r.nisChannels = readNumber(consistency["nis_channels"], consistencyAt.child("nis_channels"), "a number");
}

/// "health": the filter's counters.
void readRunHealth(const json& run, const Where& where, RunResult& r) {
  const Where healthAt = where.child("health");
  const json& health = member(run, where, "health");
  r.health.updates = readCount(health, healthAt, "updates");
  r.health.skippedNonFinite = readCount(health, healthAt, "skipped_non_finite");
  r.health.notPositiveDefinite = readCount(health, healthAt, "not_positive_definite");
  r.health.nonConvergedIterations = readCount(health, healthAt, "non_converged_iterations");
  r.health.gated = readCount(health, healthAt, "gated");
}

/// The outputs' RMSE, under the key the status calls for (the other one null or absent).
void readRunOutputs(const json& run, const Where& where, const std::string& status, RunResult& r) {
  const bool diverged = r.status == RunStatus::diverged;
  const char* outputsKey = diverged ? "outputs_rmse_until_divergence" : "outputs_rmse";
  if (find(run, "outputs_rmse") != nullptr)
    requireNull(run, where, diverged ? "outputs_rmse" : "outputs_rmse_until_divergence", status);
  if (const json* outputs = find(run, outputsKey); outputs != nullptr && !outputs->is_null()) {
    const Where outputsAt = where.child(outputsKey);
    requireObject(*outputs, outputsAt, "an object of outputs or null");
    for (const auto& item : outputs->items()) {
      r.outputNames.push_back(item.key());
      r.outputsRmse.push_back(numberOrNan(item.value(), outputsAt.child(item.key()), "filter"));
      r.outputsUncorrectedRmse.push_back(numberOrNan(item.value(), outputsAt.child(item.key()), "uncorrected"));
    }
  }
}

/// "files": the history CSV and the plot, relative to the results folder.
void readRunFiles(const json& run, const Where& where, RunResult& r) {
  const Where filesAt = where.child("files");
  const json& files = member(run, where, "files");
  r.historyFile = relativeFile(member(files, filesAt, "history"), filesAt.child("history"), "runs");
  r.plotFile = relativeFile(member(files, filesAt, "plot"), filesAt.child("plot"), "plots");
}

}  // namespace

RunResult runFromJson(const json& run, const std::string& file, const std::string& path) {
  const Where where{file, path};
  requireObject(run, where, "an object (a run as mbobs run writes it)");
  RunResult r;
  r.done = true;
  r.spec.index = static_cast<int>(readInteger(member(run, where, "index"), where.child("index"), 0, kMaxIndex,
                                              "a run index (a non-negative integer)"));
  r.model = readText(run, where, "model");
  r.sensorSet = readText(run, where, "sensor_set");
  r.filter = readText(run, where, "filter");
  r.filterPlugin = readText(run, where, "filter_plugin");
  const std::string tuning = readText(run, where, "tuning");
  if (tuning != "override" && tuning != "base")
    where.child("tuning").fail("expected \"base\" or \"override\", got " + describe(run["tuning"]));
  r.tuned = tuning == "override";
  r.modelError = readText(run, where, "model_error");
  r.spec.repetition = static_cast<int>(readInteger(member(run, where, "repetition"), where.child("repetition"), 0,
                                                   kMaxIndex, "a repetition (a non-negative integer)"));
  r.spec.seed = readSeed(member(run, where, "seed"), where.child("seed"));
  r.dt = readNumber(member(run, where, "dt"), where.child("dt"), "a positive number of seconds");
  if (!(r.dt > 0.0)) where.child("dt").fail("expected a positive number of seconds, got " + describe(run["dt"]));
  r.steps = readCount(run, where, "steps");
  const std::string status = readText(run, where, "status");
  if (status != "ok" && status != "diverged" && status != "failed")
    where.child("status").fail("expected \"ok\", \"diverged\" or \"failed\", got " + describe(run["status"]));
  r.status = parseRunStatus(status);
  const bool diverged = r.status == RunStatus::diverged;
  const char* rmseKey = diverged ? "rmse_until_divergence" : "rmse";
  requireNull(run, where, diverged ? "rmse" : "rmse_until_divergence", status);
  r.rmse = figuresFromJson(run, where, rmseKey, &r.dofNames);
  r.uncorrectedRmse = figuresFromJson(run, where, "uncorrected_rmse", nullptr);
  readRunCost(run, where, r);
  readRunConsistency(run, where, r);
  readRunHealth(run, where, r);
  readRunOutputs(run, where, status, r);
  r.scored = !run[rmseKey].is_null() || r.status == RunStatus::failed;
  const json& step = member(run, where, "diverged_at_step");
  r.divergedAtStep = step.is_null() ? -1
                                    : readInteger(step, where.child("diverged_at_step"), 0, kMaxCount,
                                                  "null or a step (a non-negative integer)");
  r.message = readText(run, where, "message");
  readRunFiles(run, where, r);
  return r;
}

json resultsToJson(const ResultsHeader& header, const std::vector<RunResult>& runs) {
  json out;
  out["experiment"] = header.experiment;
  out["complete"] = header.complete;
  out["shard"] = header.shard.whole() ? json(nullptr)
                                      : json{{"index", header.shard.index}, {"count", header.shard.count}};
  out["grid_runs"] = header.gridRuns;
  json list = json::array();
  for (const auto& r : runs)
    if (r.done) list.push_back(runToJson(r));
  out["runs"] = list;
  return out;
}

namespace {

std::vector<std::string> firstNames(const std::vector<RunResult>& runs, std::vector<std::string> RunResult::*names) {
  for (const auto& r : runs)
    if (r.done && !(r.*names).empty()) return r.*names;
  return {};
}

void csvHeader(std::ostream& out, const std::vector<std::string>& dofs, const std::vector<std::string>& outputs) {
  out << "index,model,sensor_set,filter,filter_plugin,tuning,model_error,repetition,seed,dt,steps,"
         "status,diverged_at_step";
  for (const char* prefix : {"rmse", "rmse_until_divergence", "uncorrected_rmse"})
    for (const char* quantity : {"position", "velocity", "acceleration"}) {
      out << ',' << prefix << '_' << quantity;
      for (const auto& dof : dofs) out << ',' << csvField(std::string(prefix) + "_" + quantity + "_" + dof);
    }
  out << ",us_per_step,real_time_factor,timing_repetitions,timing_concurrent,nees_mean,"
         "nees_dimension,nis_mean,nis_channels,health_updates,health_skipped_non_finite,"
         "health_not_positive_definite,health_non_converged_iterations,health_gated";
  for (const auto& name : outputs)
    out << ',' << csvField("outputs_rmse_" + name + "_filter") << ','
        << csvField("outputs_rmse_until_divergence_" + name + "_filter") << ','
        << csvField("outputs_rmse_" + name + "_uncorrected");
  out << ",message\n";
}

/// The mean and per-DOF columns of one set of figures (empty cells where there are none).
void csvFigures(std::ostream& out, const std::optional<DofFigures>& f, std::size_t dofs) {
  for (int q = 0; q < 3; ++q) {
    const auto* perDof = !f ? nullptr : q == 0 ? &f->positionPerDof : q == 1 ? &f->velocityPerDof
                                                                            : &f->accelerationPerDof;
    const double mean = !f ? NAN : q == 0 ? f->position : q == 1 ? f->velocity : f->acceleration;
    out << ',' << number(mean);
    for (std::size_t j = 0; j < dofs; ++j)
      out << ',' << (perDof != nullptr && j < perDof->size() ? number((*perDof)[j]) : std::string());
  }
}

void csvRow(std::ostream& out, const RunResult& r, const std::vector<std::string>& dofs,
            const std::vector<std::string>& outputs) {
  out << r.spec.index << ',' << csvField(r.model) << ',' << csvField(r.sensorSet) << ','
      << csvField(r.filter) << ',' << csvField(r.filterPlugin) << ',' << (r.tuned ? "override" : "base")
      << ',' << csvField(r.modelError) << ',' << r.spec.repetition << ',' << r.spec.seed << ','
      << number(r.dt) << ',' << r.steps << ',' << toString(r.status) << ','
      << (r.divergedAtStep >= 0 ? std::to_string(r.divergedAtStep) : std::string());
  // As in results.json: a diverged run's figures only in the *_until_divergence columns.
  const bool diverged = r.status == RunStatus::diverged;
  const std::optional<DofFigures> none;
  csvFigures(out, diverged ? none : r.rmse, dofs.size());
  csvFigures(out, diverged ? r.rmse : none, dofs.size());
  csvFigures(out, r.uncorrectedRmse, dofs.size());
  out << ',' << number(r.usPerStep) << ',' << number(r.realTimeFactor) << ',' << r.timingRepetitions
      << ',' << (r.timedConcurrently ? "true" : "false") << ',' << number(r.neesMean) << ','
      << r.neesDimension << ',' << number(r.nisMean) << ',' << number(r.nisChannels) << ','
      << r.health.updates << ',' << r.health.skippedNonFinite << ','
      << r.health.notPositiveDefinite << ',' << r.health.nonConvergedIterations << ','
      << r.health.gated;
  for (const auto& name : outputs) {
    double filter = NAN, uncorrected = NAN;
    for (std::size_t j = 0; j < r.outputNames.size() && r.status != RunStatus::failed; ++j)
      if (r.outputNames[j] == name && j < r.outputsRmse.size()) {
        filter = r.outputsRmse[j];
        uncorrected = r.outputsUncorrectedRmse[j];
      }
    out << ',' << (diverged ? std::string() : number(filter)) << ','
        << (diverged ? number(filter) : std::string()) << ',' << number(uncorrected);
  }
  out << ',' << csvField(r.message) << '\n';
}

}  // namespace

std::string resultsCsv(const std::vector<RunResult>& runs) {
  const auto dofs = firstNames(runs, &RunResult::dofNames);
  const auto outputs = firstNames(runs, &RunResult::outputNames);
  std::ostringstream out;
  csvHeader(out, dofs, outputs);
  for (const auto& r : runs)
    if (r.done) csvRow(out, r, dofs, outputs);
  return out.str();
}

}  // namespace mbobs::runner
