#pragma once
// Shared by the benchmark programs (each is one source file, which includes this header once):
// the models and sensor sets of the benchmarks, the estimation scenario a filter case runs
// (truth, filter model with errors, readings), the filters available in this build, and a heap
// allocation counter (malloc interposed in the program, counting only while `counting` is set).
#include <atomic>
#include <cstdlib>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mbobs/dynamics.hpp"
#include "mbobs/estimation.hpp"
#include "mbobs/filter.hpp"
#include "mbobs/model.hpp"
#include "mbobs/registry.hpp"
#include "mbobs/runner/experiment.hpp"
#include "mbobs/sensor_set.hpp"
#ifdef HAVE_MBOBS_MODEL_FOURBAR
#include "fourbar.hpp"
#endif
#ifdef HAVE_MBOBS_MODEL_FIVEBAR
#include "fivebar.hpp"
#endif
#ifdef HAVE_MBOBS_MODEL_NBAR_CHAIN
#include "nbar_chain.hpp"
#endif
#ifdef HAVE_MBOBS_MODEL_PENDULUM_CHAIN
#include "pendulum_chain.hpp"
#endif
#ifdef HAVE_MBOBS_MODEL_PLANAR
#include "planar_model.hpp"
#endif
#ifdef HAVE_MBOBS_SENSOR_GYROSCOPE
#include "gyroscope.hpp"
#endif
#ifdef HAVE_MBOBS_SENSOR_ENCODER
#include "encoder.hpp"
#endif
#ifdef HAVE_MBOBS_FILTER_ERROREKF
#include "error_ekf.hpp"
#endif
#ifdef HAVE_MBOBS_FILTER_ERROREKF_FE
#include "error_ekf_fe.hpp"
#endif
#ifdef HAVE_MBOBS_FILTER_CEKF
#include "cekf.hpp"
#endif
#ifdef HAVE_MBOBS_FILTER_DEKF
#include "dekf.hpp"
#endif
#ifdef HAVE_MBOBS_FILTER_UKF
#include "ukf.hpp"
#endif
#ifdef HAVE_MBOBS_FILTER_SSUKF
#include "ssukf.hpp"
#endif
#ifdef HAVE_MBOBS_FILTER_SCKF
#include "sckf.hpp"
#endif
#ifdef HAVE_MBOBS_FILTER_DIEKFPM
#include "diekf_pm.hpp"
#endif
#ifdef HAVE_MBOBS_FILTER_ERROREKF_EJ
#include "error_ekf_ej.hpp"
#endif
#ifdef HAVE_MBOBS_FILTER_DIRECT_EEKF_FJ
#include "direct_eekf_fj.hpp"
#endif
#ifdef HAVE_MBOBS_FILTER_DIRECT_EEKF_FE
#include "direct_eekf_fe.hpp"
#endif
#ifdef HAVE_MBOBS_FILTER_AERROREKF
#include "aerror_ekf.hpp"
#endif
#ifdef HAVE_MBOBS_FILTER_ERROREKF_SHAPING
#include "error_ekf_shaping.hpp"
#endif
#ifdef HAVE_MBOBS_FILTER_DEKFPROJECTIONS
#include "dekf_projections.hpp"
#endif
#ifdef HAVE_MBOBS_FILTER_CEKF_TR
#include "cekf_tr.hpp"
#endif
#ifdef HAVE_MBOBS_FILTER_DIEKFACC
#include "diekf_acc.hpp"
#endif

// ---- heap allocation counter: the one the allocation tests use --------------------------------
#include "../tests/support/malloc_counter.hpp"

namespace bench {
using mbobs_test::allocations;
using mbobs_test::counting;
}  // namespace bench

namespace bench {

constexpr double kDt = 5e-3;          // s
constexpr std::size_t kSteps = 400;   // 2 s of motion, then the case starts over

// ---- models and sensors ---------------------------------------------------------------------
struct SensorSpec {
  std::string plugin;  // "gyroscope" | "encoder" (linked in) or any sensor plugin ("gps", ...)
  nlohmann::json parameters;
  /// The filter's σ over the device's, as an experiment's "std_scale": empty = 1, one value =
  /// every channel, else one per channel.
  std::vector<double> stdScale = {};
};

struct ModelSpec {
  std::string name;    // "fourbar", "nbar-chain-16", ...
  std::string family;  // "fourbar", "fivebar", "nbar-chain", "pendulum-chain"
  int links = 0;       // chains only
  std::function<std::unique_ptr<mbobs::Model>()> make;
  std::vector<SensorSpec> sensors;
  std::string truthFormulation = "matrixr";  ///< of the scenario's truth (simulateGroundTruth)
  double dt = kDt;                           ///< step of the truth, the readings and every case (s)
  /// Filter parameters on this model by filter name (bench_support's filters()), replacing that
  /// filter's defaults; a filter not named keeps them.
  nlohmann::json filterParameters = nlohmann::json::object();
};

/// The parameters `filter` runs with on `model`.
inline nlohmann::json parametersOn(const ModelSpec& model, const std::string& filter, const nlohmann::json& defaults) {
  return model.filterParameters.contains(filter) ? model.filterParameters.at(filter) : defaults;
}

inline std::unique_ptr<mbobs::Sensor> makeSensor(const SensorSpec& s, const mbobs::Model& model) {
#ifdef HAVE_MBOBS_SENSOR_GYROSCOPE
  if (s.plugin == "gyroscope") return std::make_unique<mbobs::sensors::Gyroscope>(model, s.parameters);
#endif
#ifdef HAVE_MBOBS_SENSOR_ENCODER
  if (s.plugin == "encoder") return std::make_unique<mbobs::sensors::Encoder>(model, s.parameters);
#endif
  // Any other sensor from its plugin (the build tree's plugin folder is searched by default).
  return mbobs::PluginRegistry::instance().createSensor(s.plugin, model, s.parameters);
}

// The 14-DOF vehicle (a plugin: models/vehicle) as configs/vehicle-parking-lot.json drives it,
// all read from that file so the cases follow the default experiment: its model parameters (the
// car-park loop over the surveyed terrain), Δt = 4 ms, the sensor set `sensorSet` with its
// std_scale ("hall+gps": wheel Hall sensors at every step and GPS at 50 Hz; "imu+hall+gps": the
// IMU at the chassis as well) and its filters' parameters. errorEKF-projected takes errorEKF's
// with "correction": "projected" and no heading_velocity (which the projected correction does
// not support) nor linearisation_refresh_steps (it linearises at every step with readings).
// The truth is integrated by ALI3-P (matrix R with the trapezoidal rule does not converge on
// this model); the bench's own model errors (gravity, initial position) stand in for the
// experiment's truth_parameters.
inline ModelSpec vehicle(const std::string& name, const std::string& sensorSet) {
  // The runner's own reader: strict, with "${experiment_dir}" resolved.
  const auto experiment = mbobs::runner::readExperimentFile(std::string(MBOBS_SOURCE_DIR) + "/configs/vehicle-parking-lot.json");
  std::vector<SensorSpec> sensors;
  for (const auto& set : experiment.sensorSets)
    if (set.name == sensorSet)
      for (const auto& entry : set.sensors) sensors.push_back({entry.plugin, entry.parameters, entry.stdScale});
  if (sensors.empty()) throw std::runtime_error(experiment.file + ": no sensor set \"" + sensorSet + "\"");
  const auto modelParameters = experiment.modelParameters;
  ModelSpec spec{name, "vehicle", 0,
                 [modelParameters] { return mbobs::PluginRegistry::instance().createModel("vehicle", modelParameters); },
                 sensors};
  spec.truthFormulation = "ali3p";
  spec.dt = experiment.dt;
  for (const auto& f : experiment.filters) spec.filterParameters[f.plugin] = f.parameters;
  if (spec.filterParameters.contains("errorEKF")) {
    auto projected = spec.filterParameters["errorEKF"];
    projected["correction"] = "projected";
    projected.erase("heading_velocity");
    projected.erase("linearisation_refresh_steps");  // the projected correction goes through R at every step
    spec.filterParameters["errorEKF-projected"] = projected;
  }
  return spec;
}

#ifdef HAVE_MBOBS_MODEL_NBAR_CHAIN
// The closed chain: a gyroscope on the last rod, an encoder on the first (the DOF).
inline ModelSpec nbarChain(int links) {
  return {"nbar-chain-" + std::to_string(links), "nbar-chain", links,
          [links] { return std::make_unique<mbobs::models::NBarChain>(mbobs::models::NBarChainParameters(links)); },
          {{"gyroscope", {{"attach", "link" + std::to_string(links)}}}, {"encoder", {{"attach", "link1"}}}}};
}
#endif

#ifdef HAVE_MBOBS_MODEL_PENDULUM_CHAIN
// The open chain: a gyroscope on every link.
inline ModelSpec pendulumChain(int links) {
  std::vector<SensorSpec> sensors;
  for (int k = 1; k <= links; ++k) sensors.push_back({"gyroscope", {{"attach", "link" + std::to_string(k)}}});
  return {"pendulum-chain-" + std::to_string(links), "pendulum-chain", links,
          [links] {
            return std::make_unique<mbobs::models::PendulumChain>(mbobs::models::PendulumChainParameters(links));
          },
          sensors};
}
#endif

inline std::vector<ModelSpec> linkages() {
  std::vector<ModelSpec> out;
#ifdef HAVE_MBOBS_MODEL_FOURBAR
  out.push_back({"fourbar", "fourbar", 0, [] { return std::make_unique<mbobs::models::FourBar>(); },
                 {{"gyroscope", {{"attach", "coupler"}}}}});
#endif
#ifdef HAVE_MBOBS_MODEL_FIVEBAR
  out.push_back({"fivebar", "fivebar", 0, [] { return std::make_unique<mbobs::models::FiveBar>(); },
                 {{"gyroscope", {{"attach", "coupler1"}}}, {"gyroscope", {{"attach", "coupler2"}}}}});
#endif
#ifdef HAVE_MBOBS_MODEL_PLANAR
  // The same linkages described by configs/mechanisms/*.json (models/planar), same sensors:
  // what a step costs through the generic assembly instead of the hand-written model.
  for (const char* linkage : {"fourbar", "fivebar"}) {
    const std::string file = std::string(MBOBS_SOURCE_DIR) + "/configs/mechanisms/" + linkage + ".json";
    const bool four = std::string(linkage) == "fourbar";
    out.push_back({std::string("planar-") + linkage, "planar", 0,
                   [file] { return mbobs::models::planar::loadPlanarModel(file); },
                   four ? std::vector<SensorSpec>{{"gyroscope", {{"attach", "coupler"}}}}
                        : std::vector<SensorSpec>{{"gyroscope", {{"attach", "coupler1"}}},
                                                  {"gyroscope", {{"attach", "coupler2"}}}}});
  }
#endif
  return out;
}

// Every model of bench_filters: the linkages, the closed chain at N = 2 … 64, the pendulum chain
// at N = 2 … 16, and the vehicle when its plugin is found (in the build tree).
inline std::vector<ModelSpec> benchmarkModels() {
  auto out = linkages();
#ifdef HAVE_MBOBS_MODEL_NBAR_CHAIN
  for (int links : {2, 4, 8, 16, 32, 64}) out.push_back(nbarChain(links));
#endif
#ifdef HAVE_MBOBS_MODEL_PENDULUM_CHAIN
  for (int links : {2, 4, 8, 16}) out.push_back(pendulumChain(links));
#endif
  try {
    mbobs::PluginRegistry::instance().discover();
    bool found = false;
    for (const auto& p : mbobs::PluginRegistry::instance().plugins()) found = found || p.name == "vehicle";
    if (found) {
      out.push_back(vehicle("vehicle", "hall+gps"));
      out.push_back(vehicle("vehicle-imu", "imu+hall+gps"));
    }
  } catch (const std::exception&) {
  }
  return out;
}

// ---- the estimation scenario of a model -----------------------------------------------------
// Truth = the model; the filter's model = the model with the errors [gravity, initial
// position] of the reference protocol; readings synthesized from the truth at every step.
struct Scenario {
  std::unique_ptr<mbobs::Model> truth, filterModel;
  mbobs::SensorSet truthSensors, filterSensors;
  mbobs::GroundTruth groundTruth;
  std::vector<mbobs::Measurement> readings;
  mbobs::FilterSetup setup;
  /// The truth's initial state: where the bare simulation of the tracked motion starts.
  mbobs::State truthInitial;
  double dt = kDt;  ///< s
  /// ALI3-P's penalty α in errorEKF on this model, which the bare simulation uses too.
  double penalty = mbobs::Ali3pOptions{}.penalty;

  explicit Scenario(const ModelSpec& spec) {
    truth = spec.make();
    mbobs::ModelErrors errors;
    errors.kinds = {mbobs::ModelErrors::Kind::gravity, mbobs::ModelErrors::Kind::initialPosition};
    filterModel = truth->withErrors(errors);
    std::vector<double> scale;  // the filter's σ over the device's, per channel
    for (const auto& s : spec.sensors) {
      truthSensors.add(makeSensor(s, *truth));
      filterSensors.add(makeSensor(s, *filterModel));
      const auto channels = static_cast<std::size_t>(filterSensors.dimension()) - scale.size();
      for (std::size_t k = 0; k < channels; ++k)
        scale.push_back(s.stdScale.empty() ? 1.0 : s.stdScale[s.stdScale.size() == 1 ? 0 : k]);
    }
    dt = spec.dt;
    penalty = parametersOn(spec, "errorEKF", nlohmann::json::object()).value("penalty", penalty);
    groundTruth = mbobs::simulateGroundTruth(*truth, *filterModel, dt * static_cast<double>(kSteps), dt,
                                             spec.truthFormulation);
    readings = mbobs::synthesizeMeasurements(truthSensors, groundTruth, 10);
    const auto& row = groundTruth.truth;
    truthInitial.q = row.q.row(0).transpose();
    truthInitial.qp = row.qp.row(0).transpose();
    truthInitial.qpp = row.qpp.row(0).transpose();
    truthInitial.t = row.t.front();
    setup = mbobs::makeFilterSetup(*filterModel, filterSensors,
                                   Eigen::Map<const Eigen::VectorXd>(scale.data(), static_cast<Eigen::Index>(scale.size())),
                                   dt, nlohmann::json::object());
  }
};

// ---- the bare multibody simulation a filter step is compared with ----------------------------
// Both use the stepper errorEKF uses (ALI3-P, linear algebra chosen automatically, errorEKF's
// penalty on that model), whose cost
// per step is its Newton iterations times a fixed cost per iteration; the iterations depend on
// the motion (how well the trapezoidal predictor guesses the next step).
//  - tracked: the truth model from the truth's initial state, i.e. the motion the filter follows
//    (its model has the same structure and differs only in gravity). The baseline of the
//    "filter over bare" ratios: the same drive, the filter's extra work only.
//  - uncorrected: the filter's model from its own wrong initial state, a different motion (the
//    four-bar released π/16 off swings more slowly and needs 2.0 iterations a step against 2.65
//    on the tracked motion; bench_steps prints them).
enum class BareMotion { tracked, uncorrected };

struct BareSimulation {
  std::unique_ptr<mbobs::TimeStepper> stepper;
  mbobs::State initial;
};

inline BareSimulation bareSimulation(const Scenario& sc, BareMotion motion) {
  const bool tracked = motion == BareMotion::tracked;
  mbobs::Ali3pOptions options;
  options.penalty = sc.penalty;
  BareSimulation out{mbobs::makeAli3p(tracked ? *sc.truth : *sc.filterModel, options),
                     tracked ? sc.truthInitial : sc.setup.initial};
  out.stepper->reset();
  return out;
}

// ---- the filters of this build ----------------------------------------------------------------
struct FilterSpec {
  std::string name;
  std::function<std::unique_ptr<mbobs::Filter>()> make;
  nlohmann::json parameters = nlohmann::json::object();  ///< the filter's JSON parameters
};

inline std::vector<FilterSpec> filters() {
  std::vector<FilterSpec> out;
#ifdef HAVE_MBOBS_FILTER_ERROREKF
  out.push_back({"errorEKF", [] { return std::make_unique<mbobs::filters::ErrorEkf>(); }});
  // The projected correction (one Φd factorization a step, the state put back on the manifold).
  out.push_back({"errorEKF-projected", [] { return std::make_unique<mbobs::filters::ErrorEkf>(); },
                 {{"correction", "projected"}}});
#endif
#ifdef HAVE_MBOBS_FILTER_ERROREKF_FE
  out.push_back({"errorEKF_FE", [] { return std::make_unique<mbobs::filters::ErrorEkfFe>(); }});
#endif
#ifdef HAVE_MBOBS_FILTER_CEKF
  out.push_back({"CEKF", [] { return std::make_unique<mbobs::filters::Cekf>(); }});
#endif
#ifdef HAVE_MBOBS_FILTER_DEKF
  out.push_back({"DEKF", [] { return std::make_unique<mbobs::filters::Dekf>(); }});
#endif
#ifdef HAVE_MBOBS_FILTER_UKF
  out.push_back({"UKF", [] { return std::make_unique<mbobs::filters::Ukf>(); }});
#endif
#ifdef HAVE_MBOBS_FILTER_SSUKF
  out.push_back({"SSUKF", [] { return std::make_unique<mbobs::filters::Ssukf>(); }});
#endif
#ifdef HAVE_MBOBS_FILTER_SCKF
  out.push_back({"SCKF", [] { return std::make_unique<mbobs::filters::Sckf>(); }});
#endif
#ifdef HAVE_MBOBS_FILTER_DIEKFPM
  out.push_back({"DIEKFpm", [] { return std::make_unique<mbobs::filters::DiekfPm>(); }});
#endif
#ifdef HAVE_MBOBS_FILTER_ERROREKF_EJ
  out.push_back({"errorEKF_EJ", [] { return std::make_unique<mbobs::filters::ErrorEkf>(mbobs::filters::errorEkfEj()); }});
#endif
#ifdef HAVE_MBOBS_FILTER_DIRECT_EEKF_FJ
  out.push_back(
      {"Direct_eEKF_FJ", [] { return std::make_unique<mbobs::filters::ErrorEkf>(mbobs::filters::directEekfFj()); }});
#endif
#ifdef HAVE_MBOBS_FILTER_DIRECT_EEKF_FE
  out.push_back({"Direct_eEKF_FE", [] { return mbobs::filters::makeDirectEekfFe(); }});
#endif
#ifdef HAVE_MBOBS_FILTER_AERROREKF
  out.push_back({"AerrorEKF", [] { return mbobs::filters::makeAerrorEkf(); }});
#endif
#ifdef HAVE_MBOBS_FILTER_ERROREKF_SHAPING
  out.push_back({"errorEKF_shaping", [] { return mbobs::filters::makeErrorEkfShaping(); }});
#endif
#ifdef HAVE_MBOBS_FILTER_DEKFPROJECTIONS
  // The class-default noise (filters/DEKFprojections: the demo's zeros make its Q zero).
  out.push_back({"DEKFprojections", [] { return std::make_unique<mbobs::filters::DekfProjections>(); },
                 {{"transition_noise_z", 3.0461741978670857e-4}, {"transition_noise_zp", 0.76154354946677142}}});
#endif
#ifdef HAVE_MBOBS_FILTER_CEKF_TR
  out.push_back({"CEKF_TR", [] { return std::make_unique<mbobs::filters::CekfTr>(); }});
#endif
#ifdef HAVE_MBOBS_FILTER_DIEKFACC
  out.push_back({"DIEKFacc", [] { return std::make_unique<mbobs::filters::DiekfAcc>(); }});
#endif
  return out;
}

}  // namespace bench
