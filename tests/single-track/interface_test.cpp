// The single-track model's interfaces: parameters read strictly and written back, the inputs
// from a maneuver in both forms (a foreign log through the object form), the plugin by name, the
// body "chassis" for the spatial sensors, the outputs at a known state, and the model errors.
#include <cmath>
#include <functional>
#include <numbers>

#include <catch2/catch.hpp>

#include "mbobs/dynamics.hpp"
#include "mbobs/error.hpp"
#include "mbobs/kinematics.hpp"
#include "mbobs/registry.hpp"
#include "mbobs/simulation.hpp"
#include "support.hpp"

namespace {
namespace L = mbobs::single_track::layout;
using mbobs::single_track::SingleTrackModel;

std::string modelErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const mbobs::InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}
}  // namespace

TEST_CASE("single_track: parameters are read strictly and written back", "[single_track][parameters]") {
  const SingleTrackModel defaults = st::makeModel();
  const auto& p = defaults.singleTrackParameters();
  CHECK(p.mass == 982.0);
  CHECK(p.yawInertia == Approx(1605.41).margin(0.01));
  CHECK(p.wheelbase() == Approx(2.4));
  CHECK(p.frontCorneringStiffness == 0.7e5);
  CHECK(p.rearCorneringStiffness == 1.2e5);
  // parameters() reads back to the same model.
  const nlohmann::json changed = {{"mass_kg", 1200.0}, {"initial_yaw_rad", 0.3}, {"initial_position_m", {1.0, 2.0}}};
  const SingleTrackModel model = st::makeModel(changed);
  CHECK(st::makeModel(model.parameters()).parameters() == model.parameters());
  CHECK(model.parameters()["mass_kg"] == 1200.0);
  CHECK_FALSE(model.parameters().contains("maneuver"));
  auto error = [](const nlohmann::json& j) { return modelErrorOf([&] { st::makeModel(j); }); };
  CHECK(error({{"mass", 900}}).rfind("single_track parameters: unknown key 'mass'; did you mean 'mass_kg'? (valid keys: "
                                     "base_directory, cg_height_m,", 0) == 0);
  CHECK(error({{"mass_kg", -1}}) == "single_track parameters/mass_kg: expected a positive number, got -1.000000");
  CHECK(error({{"front_cornering_stiffness_N_rad", 0}}).find("front_cornering_stiffness_N_rad: expected a positive") !=
        std::string::npos);
  CHECK(error({{"initial_position_m", {1.0}}}) == "single_track parameters/initial_position_m: expected 2 numbers, got 1");
  CHECK(error({{"maneuver", ""}}) == "single_track parameters/maneuver: expected a file name, got \"\"");
  CHECK(error({{"maneuver", "/nonexistent/m.csv"}}) == "/nonexistent/m.csv: cannot open the maneuver file");
  CHECK(error({{"maneuver", {{"file", "x.csv"}, {"columns", {{"steering", "s"}}}}}}) ==
        "single_track parameters/maneuver/columns: unknown key 'steering' (valid keys: "
        "longitudinal_acceleration_m_s2, steering_rad)");
}

TEST_CASE("single_track: the inputs from a maneuver, also a foreign log without an acceleration", "[single_track][inputs]") {
  const std::string own = st::writeTemporary("own.csv", "t_s,steering_rad,longitudinal_acceleration_m_s2,note\n"
                                                        "0,0.01,1,\n2,0.03,-1,x\n");
  const SingleTrackModel model = st::makeModel({{"maneuver", own}});
  CHECK(model.inputNames() == std::vector<std::string>{"steering_rad", "longitudinal_acceleration_m_s2"});
  Eigen::VectorXd in(2);
  model.inputs(1.0, in);
  CHECK(in[0] == Approx(0.02));
  CHECK(in[1] == Approx(0.0).margin(1e-15));
  // A track log: the road-wheel angle under another name, no acceleration, its clock from 149.99 s.
  const std::string log = st::writeTemporary("drive.csv", "t_s,ax_mps2,steer_rad,vy_mps\n"
                                                          "149.99,-3.6,0.01,0.2\n150,-3.5,0.03,\n150.01,-3.5,0.02,\n");
  const nlohmann::json spec = {{"file", "drive.csv"},
                               {"time_origin_s", 149.99},
                               {"columns", {{"steering_rad", "steer_rad"}, {"longitudinal_acceleration_m_s2", nullptr}}}};
  const SingleTrackModel track =
      st::makeModel({{"maneuver", spec}, {"base_directory", std::filesystem::path(log).parent_path().string()}});
  track.inputs(0.005, in);
  CHECK(in[0] == Approx(0.02).margin(1e-12));
  CHECK(in[1] == 0.0);
  CHECK(track.parameters()["maneuver"]["columns"]["longitudinal_acceleration_m_s2"].is_null());
  // The feed-forward: the force along u is m·ax, the steered wheel's −Fyf sin δ included (at
  // t = 2 s: δ = 0.03, ax = −1, straight running, so αf = δ).
  const SingleTrackModel pushed = st::makeModel({{"maneuver", own}});
  mbobs::Kinematics kinematics(pushed);
  const mbobs::State s = mbobs::initialState(pushed, kinematics);
  Eigen::VectorXd Q(L::n);
  pushed.forces(s.q, s.qp, 2.0, Q);
  const auto axles = pushed.axles(s.q, s.qp, 2.0);
  CHECK(axles.frontSlip == Approx(0.03));
  CHECK(Q[L::r] == Approx(-982.0).epsilon(1e-12));
  CHECK(Q[L::r + 1] == Approx(axles.frontForce * std::cos(0.03)).epsilon(1e-12));
  // So the simulated car's body-x acceleration u·r̈ is the measured one at every instant, in a
  // turn too (sideslip and yaw rate build up over the run).
  const std::string turning = st::writeTemporary("turning.csv", "t_s,steering_rad,longitudinal_acceleration_m_s2\n"
                                                                "0,0,0.5\n1,0.05,-2\n3,0.08,1\n");
  const SingleTrackModel car = st::makeModel({{"maneuver", turning}});
  mbobs::Kinematics carKinematics(car);
  auto stepper = mbobs::makeFormulation(car, "ali3p");
  const mbobs::Trajectory run = mbobs::simulate(car, *stepper, mbobs::initialState(car, carKinematics), 3.0, 0.005);
  double worst = 0.0;
  for (Eigen::Index i = 1; i < static_cast<Eigen::Index>(run.size()); ++i) {
    const Eigen::Vector3d u = run.q.row(i).segment<3>(L::u).transpose();
    const Eigen::Vector3d acceleration = run.qpp.row(i).segment<3>(L::r).transpose();
    car.inputs(run.t[static_cast<std::size_t>(i)], in);
    worst = std::max(worst, std::abs(u.dot(acceleration) - in[1]));
  }
  const Eigen::Index last = static_cast<Eigen::Index>(run.size()) - 1;
  CHECK(std::abs(run.qp(last, L::yaw)) > 0.3);  // a real turn
  CHECK(worst < 1e-8);
}

TEST_CASE("single_track: plugin, body, outputs under the vehicle's names", "[single_track][outputs]") {
  auto& registry = mbobs::PluginRegistry::instance();
  const auto plugin = registry.createModel("single_track", {{"initial_speed_m_s", 12.0}});
  CHECK(plugin->name() == "single_track");
  CHECK(plugin->dofCount() == 3);
  CHECK(plugin->coordinateIndex("yaw") == L::yaw);
  CHECK(plugin->coordinateIndex("x") == 0);
  const auto body = plugin->spatialBody("chassis");
  CHECK(body.pointIndex == L::r);
  CHECK(body.zAxisIndex == L::w);
  // A known state: heading 0.4 rad, body velocity (20, −0.5) m/s, yaw rate 0.3 rad/s, body
  // acceleration (1, 6) m/s².
  const SingleTrackModel model = st::makeModel();
  const double psi = 0.4, c = std::cos(psi), s = std::sin(psi), vx = 20.0, vy = -0.5, r = 0.3;
  Eigen::VectorXd q(L::n), qp(L::n), qpp = Eigen::VectorXd::Zero(L::n);
  q << 0, 0, 0.5, psi, c, s, 0, -s, c, 0, 0, 0, 1;
  qp << vx * c - vy * s, vx * s + vy * c, 0, r, -s * r, c * r, 0, -c * r, -s * r, 0, 0, 0, 0;
  qpp.head<2>() << 1.0 * c - 6.0 * s, 1.0 * s + 6.0 * c;
  const auto names = model.outputNames();
  Eigen::VectorXd out(static_cast<Eigen::Index>(names.size()));
  model.outputs(q, qp, qpp, 0.0, out);
  auto value = [&](const std::string& name) {
    const auto it = std::find(names.begin(), names.end(), name);
    REQUIRE(it != names.end());
    return out[it - names.begin()];
  };
  CHECK(value("speed_m_s") == Approx(std::hypot(vx, vy)));
  CHECK(value("yaw_rate_rad_s") == Approx(r));
  CHECK(value("sideslip_rad") == Approx(std::atan2(vy, vx)));
  CHECK(value("longitudinal_acceleration_m_s2") == Approx(1.0));
  CHECK(value("lateral_acceleration_m_s2") == Approx(6.0));
  CHECK(value("longitudinal_velocity_m_s") == Approx(vx));
  CHECK(value("lateral_velocity_m_s") == Approx(vy));
  // The textbook slip angles at δ = 0: αf = −(vy + a r)/vx, αr = −(vy − b r)/vx.
  CHECK(value("front_slip_angle_rad") == Approx(-(vy + 1.33 * r) / vx).epsilon(1e-12));
  CHECK(value("rear_slip_angle_rad") == Approx(-(vy - 1.07 * r) / vx).epsilon(1e-12));
  CHECK(value("rear_lateral_force_N") == Approx(1.2e5 * -(vy - 1.07 * r) / vx).epsilon(1e-12));
  CHECK(modelErrorOf([&] {
          Eigen::VectorXd few(3);
          model.outputs(q, qp, qpp, 0.0, few);
        }) == "model 'single_track' has 12 outputs, asked for 3");
}

TEST_CASE("single_track: model errors", "[single_track][errors]") {
  using Kind = mbobs::ModelErrors::Kind;
  const SingleTrackModel model = st::makeModel();
  mbobs::ModelErrors errors;
  errors.kinds = {Kind::initialPosition, Kind::initialVelocity, Kind::mass};
  errors.scale = 2.0;
  const auto bad = model.withErrors(errors);
  CHECK(bad->parameters()["mass_kg"] == Approx(982.0 * 1.2));
  CHECK(bad->parameters()["initial_speed_m_s"] == Approx(22.0));
  CHECK(bad->parameters()["initial_yaw_rad"] == Approx(0.1));
  CHECK(bad->parameters()["initial_position_m"][0] == Approx(2.0));
  CHECK(bad->parameters()["yaw_inertia_kg_m2"] == model.parameters()["yaw_inertia_kg_m2"]);
  for (const Kind kind : {Kind::gravity, Kind::dampingRemoved, Kind::dampingAdded, Kind::barLength, Kind::constantTorque}) {
    mbobs::ModelErrors one;
    one.kinds = {kind};
    const std::string message = modelErrorOf([&] { model.withErrors(one); });
    INFO(message);
    CHECK(message.rfind("model 'single_track' has no ", 0) == 0);
    CHECK(message.find("the model error '" + mbobs::ModelErrors::name(kind) + "' cannot be applied") !=
          std::string::npos);
  }
  mbobs::ModelErrors negative;
  negative.kinds = {Kind::mass};
  negative.scale = -10.0;
  CHECK(modelErrorOf([&] { model.withErrors(negative); }) ==
        "model 'single_track': the model errors leave a non-positive mass (scale -10.000000)");
}
