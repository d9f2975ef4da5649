// `mbobs estimate MODEL --filter NAME --sensors SPEC...`: the protocol of the toolbox
// MBDS/mbde-matlab's demo_run_observer_offline.m on one model, one sensor set and one filter, with
// the accuracy and cost figures.
#include <cmath>
#include <cstdio>
#include <memory>

#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "json_file.hpp"
#include "mbobs/error.hpp"
#include "mbobs/estimation.hpp"
#include "mbobs/model_errors.hpp"
#include "mbobs/registry.hpp"
#include "mbobs/sensor_spec.hpp"
#include "mbobs/runner/experiment.hpp"
#include "option_values.hpp"
#include "output_file.hpp"
#include "signal_watch.hpp"

namespace mbobs::cli {
namespace {

struct EstimateOptions {
  std::string model;
  std::string filter = "errorEKF";
  std::vector<std::string> sensors;
  double duration = 10.0;
  double dt = 0.005;
  std::string truthFormulation = "matrixr";
  std::string seed = "10";  ///< parsed by parseSeed (CLI11 would wrap -1 to 2^64 - 1)
  std::vector<std::string> errors{"gravity", "initial_position"};
  double errorScale = 1.0;
  double stdScale = 1.0;
  std::string modelParameters;
  std::string filterParameters;
  int timingRepetitions = 1;
  std::string out;
  bool force = false;
};

/// Known plugin of a kind? An unknown name is the user's mistake (exit 2).
bool knows(PluginKind kind, const std::string& name) {
  for (const auto& plugin : PluginRegistry::instance().plugins())
    if (plugin.kind == kind && plugin.name == name) return true;
  return false;
}

template <class Create>
auto create(PluginKind kind, const std::string& name, const std::string& what, Create&& make) {
  const bool known = knows(kind, name);
  try {
    return make();
  } catch (const PluginError& e) {
    if (!known) throw InputError(e.what());
    throw;
  } catch (const InputError& e) {
    throw InputError(what + ": " + e.what());
  }
}

void writeEstimateCsv(std::FILE* out, const Model& model, const GroundTruth& truth,
                      const EstimationResult& r, double dt) {
  const auto& names = model.coordinateNames();
  const auto& dofs = model.independentIndices();
  std::fprintf(out, "t");
  for (const char* quantity : {"", "_dot", "_ddot"})
    for (int c : dofs) {
      const std::string base = names[static_cast<std::size_t>(c)] + quantity;
      std::fprintf(out, ",%s_true,%s_estimate,%s_uncorrected", base.c_str(), base.c_str(),
                   base.c_str());
      if (quantity[0] == '\0' || std::string(quantity) == "_dot") std::fprintf(out, ",%s_std", base.c_str());
    }
  std::fprintf(out, "\n");
  for (Eigen::Index i = 0; i < r.q.rows(); ++i) {
    std::fprintf(out, "%.17g", static_cast<double>(i) * dt);
    for (int kind = 0; kind < 3; ++kind)
      for (std::size_t j = 0; j < dofs.size(); ++j) {
        const int c = dofs[j];
        const auto& t = kind == 0 ? truth.truth.q : kind == 1 ? truth.truth.qp : truth.truth.qpp;
        const auto& e = kind == 0 ? r.q : kind == 1 ? r.qp : r.qpp;
        const auto& u = kind == 0 ? truth.uncorrected.q : kind == 1 ? truth.uncorrected.qp
                                                        : truth.uncorrected.qpp;
        std::fprintf(out, ",%.17g,%.17g,%.17g", t(i, c), e(i, c), u(i, c));
        if (kind < 2) {
          const double s = kind == 0 ? r.positionStd(i, static_cast<Eigen::Index>(j))
                                     : r.velocityStd(i, static_cast<Eigen::Index>(j));
          if (std::isfinite(s)) std::fprintf(out, ",%.17g", s);
          else std::fprintf(out, ",");
        }
      }
    std::fprintf(out, "\n");
  }
}

void printErrors(const char* label, const DofErrors& e) {
  std::printf("  %-12s position %.6g  velocity %.6g  acceleration %.6g\n", label,
              e.meanPosition(), e.meanVelocity(), e.meanAcceleration());
}

/// The options' values, before anything is created (exit 2 for each).
void checkEstimateOptions(const EstimateOptions& o) {
  if (!(o.duration > 0.0) || !std::isfinite(o.duration))
    throw InputError("--duration: expected a positive number of seconds");
  if (!(o.dt > 0.0) || !std::isfinite(o.dt)) throw InputError("--dt: expected a positive number of seconds");
  if (o.duration / o.dt > 1e7) throw InputError("--duration/--dt: more than 1e7 steps");
  if (!(o.stdScale > 0.0) || !std::isfinite(o.stdScale))
    throw InputError("--std-scale: expected a positive number");
  if (!std::isfinite(o.errorScale)) throw InputError("--error-scale: expected a finite number");
  if (o.sensors.empty()) throw InputError("--sensors: give at least one sensor, e.g. gyroscope:coupler");
  if (o.timingRepetitions < 1 || o.timingRepetitions > runner::kMaxTimingRepetitions)
    throw InputError("--timing-repetitions: expected an integer from 1 to " +
                     std::to_string(runner::kMaxTimingRepetitions) + ", got " + std::to_string(o.timingRepetitions));
}

/// The summary on stdout; returns the exit code (1 for a diverged run).
int printEstimate(const EstimateOptions& o, const SensorSet& filterSensors, const GroundTruth& groundTruth,
                  const EstimationResult& result, std::uint64_t seed, const std::string& path) {
  std::printf("estimated %s with %s: %lld steps of %g s, seed %llu, sensors", o.model.c_str(),
              o.filter.c_str(), static_cast<long long>(groundTruth.steps()), o.dt,
              static_cast<unsigned long long>(seed));
  for (std::size_t k = 0; k < filterSensors.size(); ++k) std::printf(" %s", filterSensors[k].name().c_str());
  std::printf("\n  estimate     %s\n", path.c_str());
  // A diverged run's errors cover only the steps before it diverged: say so on the same line,
  // so that a short, small-looking RMSE is never read as a result.
  if (result.diverged)
    std::printf("  RMSE of the DOFs only up to step %lld, where the filter DIVERGED (not a result; mean "
                "over DOFs; rad, rad/s, rad/s^2 for angles):\n",
                static_cast<long long>(result.divergedAtStep));
  else
    std::printf("  RMSE of the DOFs (mean over DOFs; rad, rad/s, rad/s^2 for angles):\n");
  printErrors(o.filter.c_str(), result.filter);
  printErrors("uncorrected", result.uncorrected);
  std::printf("  cost         %.2f us/step, real-time factor %.1f (median of %d run%s)\n",
              result.microsecondsPerStep, result.realTimeFactor, o.timingRepetitions,
              o.timingRepetitions == 1 ? "" : "s");
  std::printf("  consistency  mean NEES %.3g over %d estimated quantities\n", result.neesMean,
              result.neesDimension);
  const auto& h = result.health;
  std::printf("  health       updates %ld, non-finite readings skipped %ld, covariance not PD %ld, "
              "non-converged iterations %ld\n",
              h.updates, h.skippedNonFinite, h.notPositiveDefinite, h.nonConvergedIterations);
  if (result.diverged) {
    std::printf("  status       diverged at step %lld: %s\n", static_cast<long long>(result.divergedAtStep),
                result.message.c_str());
    return kExitRunFailed;
  }
  std::printf("  status       ok\n");
  return kExitOk;
}

int runEstimate(const EstimateOptions& o) {
  checkEstimateOptions(o);
  const std::uint64_t seed = parseSeed(o.seed, "--seed");

  auto& registry = PluginRegistry::instance();
  nlohmann::json modelParameters = nlohmann::json::object();
  if (!o.modelParameters.empty()) modelParameters = readJsonFile(o.modelParameters, "--model-params");
  nlohmann::json filterParameters = nlohmann::json::object();
  if (!o.filterParameters.empty())
    filterParameters = readJsonFile(o.filterParameters, "--filter-params");

  auto truth = create(PluginKind::model, o.model, "model '" + o.model + "'",
                      [&] { return registry.createModel(o.model, modelParameters); });
  ModelErrors errors;
  errors.scale = o.errorScale;
  for (const auto& name : o.errors)
    if (name != "none") errors.kinds.push_back(ModelErrors::parse(name));
  auto filterModel = truth->withErrors(errors);

  SensorSet truthSensors, filterSensors;
  for (const auto& text : o.sensors) {
    const auto spec = parseSensorSpec(text);
    truthSensors.add(create(PluginKind::sensor, spec.plugin, "--sensors '" + text + "'",
                            [&] { return registry.createSensor(spec.plugin, *truth, spec.parameters); }));
    filterSensors.add(create(PluginKind::sensor, spec.plugin, "--sensors '" + text + "'", [&] {
      return registry.createSensor(spec.plugin, *filterModel, spec.parameters);
    }));
  }
  // Check the filter name before the (slower) ground truth.
  create(PluginKind::filter, o.filter, "filter '" + o.filter + "'",
         [&] { return registry.createFilter(o.filter); });

  const SignalWatch signals;  // a signal removes the temporary output file
  const bool defaultPath = o.out.empty();
  const std::string path = defaultPath ? o.model + "-" + o.filter + "-estimate.csv" : o.out;
  OutputFile output(path, defaultPath && !o.force ? OutputFile::Existing::keep
                                                  : OutputFile::Existing::replace);

  const auto groundTruth = simulateGroundTruth(*truth, *filterModel, o.duration, o.dt, o.truthFormulation);
  const auto measurements = synthesizeMeasurements(truthSensors, groundTruth, seed);
  const auto setup = makeFilterSetup(*filterModel, filterSensors,
                                     Eigen::VectorXd::Constant(filterSensors.dimension(), o.stdScale),
                                     o.dt, filterParameters);
  EstimationOptions options;
  options.keepHistory = true;
  options.timingRepetitions = o.timingRepetitions;
  const auto result = runEstimation(
      [&] {
        return create(PluginKind::filter, o.filter, "filter '" + o.filter + "'",
                      [&] { return registry.createFilter(o.filter); });
      },
      setup, groundTruth, measurements, options);

  writeEstimateCsv(output.stream(), *filterModel, groundTruth, result, o.dt);
  output.commit();

  return printEstimate(o, filterSensors, groundTruth, result, seed, path);
}

}  // namespace

Command addEstimateCommand(CLI::App& parent) {
  auto o = std::make_shared<EstimateOptions>();
  auto* app = parent.add_subcommand(
      "estimate",
      "Run one filter on the reference protocol: ground truth from the exact MODEL, the filter "
      "on a copy with deliberate errors, synthetic noisy readings from the truth; prints the "
      "RMSE of the DOFs' position, velocity and acceleration for the filter and the uncorrected "
      "model, and the cost per step. Writes the DOF histories as CSV.");
  app->add_option("MODEL", o->model, "Model plugin, e.g. fourbar or fivebar")->required()->type_name("");
  app->add_option("--filter", o->filter, "Filter plugin: errorEKF, errorEKF_FE, CEKF, DEKF, UKF, SCKF, DIEKFpm, ...")
      ->type_name("NAME")->capture_default_str();
  app->add_option("--sensors", o->sensors,
                  "Sensor as PLUGIN:ATTACH[:key=value,...], e.g. gyroscope:coupler, encoder:crank1, "
                  "accelerometer:crank:position_m=[2,0],axis_angle_rad=1.5708; repeatable")
      ->type_name("SPEC")->required()->take_all();
  app->add_option("--duration", o->duration, "Simulated time in seconds (> 0)")
      ->type_name("SECONDS")->capture_default_str();
  app->add_option("--dt", o->dt, "Filter and simulation step in seconds (> 0)")
      ->type_name("SECONDS")->capture_default_str();
  app->add_option("--truth-formulation", o->truthFormulation,
                  "Integrator of the truth and uncorrected model: matrixr (the reference protocol) or "
                  "ali3p (started from the initial accelerations; for stiff models such as the vehicle)")
      ->check(CLI::IsMember({"matrixr", "matrixr-euler", "lagrange-baumgarte", "ali3p", "ali3p-dense", "ali3p-sparse"}))
      ->capture_default_str();
  app->add_option("--seed", o->seed,
                  "Seed of the measurement noise, an integer from 0 to 2^64 - 1 (same seed, same numbers)")
      ->type_name("SEED")
      ->capture_default_str();
  app->add_option("--errors", o->errors,
                  "Model errors of the filter's model (comma-separated): gravity, initial_position, "
                  "initial_velocity, damping_removed, damping_added, bar_length, mass, "
                  "constant_torque, or none")
      ->delimiter(',')->type_name("LIST")->capture_default_str();
  app->add_option("--error-scale", o->errorScale, "Scale of every model error")->capture_default_str();
  app->add_option("--std-scale", o->stdScale,
                  "kappa: the filter assumes kappa*sigma for every sensor (the readings use sigma)")
      ->capture_default_str();
  app->add_option("--model-params", o->modelParameters, "JSON file with model parameters")
      ->type_name("FILE.json");
  app->add_option("--filter-params", o->filterParameters,
                  "JSON file with filter parameters; omitted keys take the filter's defaults for the model")
      ->type_name("FILE.json");
  app->add_option("--timing-repetitions", o->timingRepetitions,
                  "Run the filter this many times (1 to 1000) and report the median time")
      ->capture_default_str();
  app->add_option("--out", o->out,
                  "CSV file for the DOF histories (replaced if it exists). Default: "
                  "<MODEL>-<FILTER>-estimate.csv, never replaced without --force")
      ->type_name("FILE.csv");
  app->add_flag("--force", o->force, "Replace an existing file at the default output path");
  app->footer("Exit codes: 0 ok, 1 the filter diverged or the run failed, 2 bad input.");
  return {app, [o] { return runEstimate(*o); }};
}

}  // namespace mbobs::cli
