#pragma once
// Shared by the benchmark programs (each is one source file, which includes this header once):
// the models and sensor sets of the benchmarks, the estimation scenario a filter case runs
// (truth, filter model with errors, readings), the filters available in this build, and a heap
// allocation counter (malloc interposed in the program, counting only while `counting` is set).
#include <atomic>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mbobs/estimation.hpp"
#include "mbobs/filter.hpp"
#include "mbobs/model.hpp"
#include "mbobs/registry.hpp"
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
#ifdef HAVE_MBOBS_FILTER_SCKF
#include "sckf.hpp"
#endif
#ifdef HAVE_MBOBS_FILTER_DIEKFPM
#include "diekf_pm.hpp"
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
};

struct ModelSpec {
  std::string name;    // "fourbar", "nbar-chain-16", ...
  std::string family;  // "fourbar", "fivebar", "nbar-chain", "pendulum-chain"
  int links = 0;       // chains only
  std::function<std::unique_ptr<mbobs::Model>()> make;
  std::vector<SensorSpec> sensors;
  std::string truthFormulation = "matrixr";  ///< of the scenario's truth (simulateGroundTruth)
  /// Parameters of the "errorEKF" case (and its phases) on this model instead of the defaults;
  /// null: the defaults.
  nlohmann::json errorEkfParameters = nullptr;
};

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

// The 14-DOF vehicle (a plugin: models/vehicle) on the car-park loop over the plane, with the
// seed paper's wheel Hall sensors and GPS (the GPS reads every 4th step of 5 ms). Its truth is
// integrated by ALI3-P: matrix R with the trapezoidal rule does not converge on this model.
inline ModelSpec vehicle() {
  std::vector<SensorSpec> sensors;
  for (const char* wheel : {"fl", "fr", "rl", "rr"})
    sensors.push_back({"wheel_encoder", {{"attach", std::string("wheel_angle_") + wheel}}});
  sensors.push_back({"gps", {{"attach", "chassis"}, {"period_s", 0.02}}});
  ModelSpec spec{"vehicle", "vehicle", 0,
                 [] {
                   return mbobs::PluginRegistry::instance().createModel(
                       "vehicle", {{"maneuver", std::string(MBOBS_SOURCE_DIR) + "/configs/maneuvers/carpark-loop.csv"}});
                 },
                 sensors};
  spec.truthFormulation = "ali3p";
  return spec;
}

// The errorEKF parameters of a shipped experiment (its first "errorEKF" filter entry).
inline nlohmann::json shippedErrorEkfParameters(const std::string& experiment) {
  const std::string file = std::string(MBOBS_SOURCE_DIR) + "/configs/" + experiment;
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file + ": cannot open");
  const auto json = nlohmann::json::parse(in);
  for (const auto& filter : json.at("filters"))
    if (filter.at("plugin") == "errorEKF") return filter.at("parameters");
  throw std::runtime_error(file + ": no errorEKF filter");
}

// The vehicle of vehicle() with the IMU set of configs/vehicle-parking-lot.json (accelerometer
// and gyroscope at the chassis every step, the four wheel Hall sensors, GPS every 4th step),
// and errorEKF with that experiment's parameters (the dynamic acceleration Jacobian, 14 error
// states, sequential updates, the position-problem correction, heading_velocity).
inline ModelSpec vehicleImu() {
  ModelSpec spec = vehicle();
  spec.name = "vehicle-imu";
  spec.sensors.insert(spec.sensors.begin(), {"imu", {{"attach", "chassis"}, {"period_s", kDt}}});
  spec.errorEkfParameters = shippedErrorEkfParameters("vehicle-parking-lot.json");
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
      out.push_back(vehicle());
      out.push_back(vehicleImu());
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

  explicit Scenario(const ModelSpec& spec) {
    truth = spec.make();
    mbobs::ModelErrors errors;
    errors.kinds = {mbobs::ModelErrors::Kind::gravity, mbobs::ModelErrors::Kind::initialPosition};
    filterModel = truth->withErrors(errors);
    for (const auto& s : spec.sensors) {
      truthSensors.add(makeSensor(s, *truth));
      filterSensors.add(makeSensor(s, *filterModel));
    }
    groundTruth = mbobs::simulateGroundTruth(*truth, *filterModel, kDt * static_cast<double>(kSteps), kDt,
                                             spec.truthFormulation);
    readings = mbobs::synthesizeMeasurements(truthSensors, groundTruth, 10);
    setup = mbobs::makeFilterSetup(*filterModel, filterSensors,
                                   Eigen::VectorXd::Ones(filterSensors.dimension()), kDt,
                                   nlohmann::json::object());
  }
};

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
#ifdef HAVE_MBOBS_FILTER_SCKF
  out.push_back({"SCKF", [] { return std::make_unique<mbobs::filters::Sckf>(); }});
#endif
#ifdef HAVE_MBOBS_FILTER_DIEKFPM
  out.push_back({"DIEKFpm", [] { return std::make_unique<mbobs::filters::DiekfPm>(); }});
#endif
  return out;
}

}  // namespace bench
