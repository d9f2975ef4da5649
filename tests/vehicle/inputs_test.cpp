// The vehicle's inputs and interfaces: the maneuver CSV (interpolation, held ends, strict reading
// with file:line), JSON parameter errors, relative file names, the plugin by name, model errors,
// and the outputs.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <Eigen/Geometry>

#include "maneuver.hpp"
#include "mbobs/error.hpp"
#include "mbobs/kinematics.hpp"
#include "mbobs/model_errors.hpp"
#include "mbobs/registry.hpp"
#include "mbobs/simulation.hpp"
#include "support.hpp"

namespace {

namespace L = mbobs::vehicle::layout;
using mbobs::vehicle::Maneuver;
using mbobs::vehicle::VehicleModel;

const std::string kHeader = "t_s,steering_rad,drive_torque_Nm,brake_pressure_Pa\n";

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const mbobs::InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

}  // namespace

TEST_CASE("maneuver: linear interpolation with the right-hand slope, held at the ends", "[vehicle][maneuver]") {
  const Maneuver m = Maneuver::fromText(kHeader + "1,0.1,100,0\n2,0.3,0,5e5\r\n4,0.3,50,1e5\n\n\n", "test.csv");
  CHECK(m.size() == 3);
  CHECK(m.startTime() == 1.0);
  CHECK(m.endTime() == 4.0);
  auto at = m.at(0.0);  // before the table: the first row, no rate
  CHECK(at.steering == 0.1);
  CHECK(at.steeringRate == 0.0);
  CHECK(at.driveTorque == 100.0);
  at = m.at(1.5);
  CHECK(at.steering == Approx(0.2));
  CHECK(at.steeringRate == Approx(0.2));
  CHECK(at.driveTorque == Approx(50.0));
  CHECK(at.brakePressure == Approx(2.5e5));
  at = m.at(2.0);  // on a row: the segment to its right
  CHECK(at.steering == Approx(0.3));
  CHECK(at.steeringRate == 0.0);
  at = m.at(1.0);
  CHECK(at.steeringRate == Approx(0.2));
  at = m.at(3.0);
  CHECK(at.driveTorque == Approx(25.0));
  CHECK(at.brakePressure == Approx(3e5));
  at = m.at(9.0);  // after: the last row
  CHECK(at.steering == 0.3);
  CHECK(at.driveTorque == 50.0);
  CHECK(at.brakePressure == 1e5);
  CHECK(at.steeringRate == 0.0);
  const Maneuver none;
  CHECK(none.empty());
  CHECK(none.at(3.0).driveTorque == 0.0);
}

TEST_CASE("maneuver: the columns may come in any order, with others beside them", "[vehicle][maneuver]") {
  const auto plain = Maneuver::fromText(kHeader + "0,0.1,10,0\n2,0.3,50,1e5\n", "plain.csv");
  // Reordered, with a recorded log's sensor columns (empty cells: no reading) and a note.
  const auto log = Maneuver::fromText(
      "brake_pressure_Pa,gps:chassis/0,t_s,note,drive_torque_Nm,steering_rad\n"
      "0,,0,start,10,0.1\n"
      "1e5,3.5,2,,50,0.3\n",
      "log.csv");
  for (const double t : {-1.0, 0.0, 0.5, 1.0, 2.0, 3.0}) {
    const auto a = plain.at(t), b = log.at(t);
    CHECK(a.steering == b.steering);
    CHECK(a.steeringRate == b.steeringRate);
    CHECK(a.driveTorque == b.driveTorque);
    CHECK(a.brakePressure == b.brakePressure);
  }
  CHECK(log.at(1.0).driveTorque == Approx(30.0));
  auto error = [](const std::string& text) { return errorOf([&] { Maneuver::fromText(text, "m.csv"); }); };
  // Only the four columns are read: a bad cell elsewhere is not an error, one of them is.
  CHECK(contains(error("t_s,x,steering_rad,drive_torque_Nm,brake_pressure_Pa\n0,?,0,zero,0\n"),
                 "m.csv:2: column drive_torque_Nm: expected a finite number, got \"zero\""));
}

TEST_CASE("maneuver: a foreign log through the object form (mapped columns, null inputs, time origin)",
          "[vehicle][maneuver]") {
  // A track log: steering under its own name, no torque or pressure, a clock starting at 149.99 s.
  const std::filesystem::path file = vt::writeTemporary(
      "track.csv", "t_s,ax_mps2,steer_rad,vy_mps\n149.99,-3.6,0.01,0.2\n150,-3.5,0.03,\n150.01,-3.5,0.02,\n");
  const nlohmann::json spec = {{"file", "track.csv"},
                               {"time_origin_s", 149.99},
                               {"columns", {{"steering_rad", "steer_rad"}, {"drive_torque_Nm", nullptr},
                                            {"brake_pressure_Pa", nullptr}}}};
  const VehicleModel model = vt::makeModel({{"maneuver", spec}, {"base_directory", file.parent_path().string()}});
  const auto at = model.maneuver().at(0.005);
  CHECK(at.steering == Approx(0.02).margin(1e-12));
  CHECK(at.steeringRate == Approx(2.0).epsilon(1e-9));
  CHECK(at.driveTorque == 0.0);
  CHECK(at.brakePressure == 0.0);
  CHECK(model.maneuver().at(-1.0).steering == 0.01);
  // Written back resolved: every input listed (the optional feed-forward input unmapped), with
  // the time column and origin.
  const nlohmann::json resolved = {{"file", "track.csv"},
                                   {"columns", {{"steering_rad", "steer_rad"}, {"drive_torque_Nm", nullptr},
                                                {"brake_pressure_Pa", nullptr},
                                                {"longitudinal_acceleration_m_s2", nullptr}}},
                                   {"time_column", "t_s"},
                                   {"time_origin_s", 149.99}};
  CHECK(model.parameters()["maneuver"] == resolved);
  // Without "columns" every input is read under its own name: the track log lacks them.
  auto error = [&](const nlohmann::json& m) {
    return errorOf([&] { vt::makeModel({{"maneuver", m}, {"base_directory", file.parent_path().string()}}); });
  };
  CHECK(contains(error({{"file", "track.csv"}}),
                 "track.csv:1: expected a header with the columns t_s,steering_rad,drive_torque_Nm,brake_pressure_Pa "
                 "(any order, other columns allowed); missing 'steering_rad', 'drive_torque_Nm', 'brake_pressure_Pa'"));
  CHECK(contains(error({{"file", "track.csv"}, {"columns", {{"steer_rad", "steer_rad"}}}}),
                 "vehicle parameters/maneuver/columns: unknown key 'steer_rad'; did you mean 'steering_rad'?"));
  // A bad cell names the file's column.
  const std::filesystem::path bad = vt::writeTemporary("track-bad.csv", "t_s,steer_rad\n149.99,0.01\n150,x\n");
  CHECK(contains(error({{"file", "track-bad.csv"}, {"columns", {{"steering_rad", "steer_rad"}, {"drive_torque_Nm", nullptr},
                                                                 {"brake_pressure_Pa", nullptr}}}}),
                 "track-bad.csv:3: column steer_rad: expected a finite number, got \"x\""));
  // A mapped pressure column keeps its check, under the file's name for it.
  const Maneuver pressure = Maneuver::fromText("t_s,s,p\n0,0,1\n1,0,2\n", "p.csv",
                                               mbobs::TimeSeriesSource::fromJson(
                                                   {{"file", "p.csv"}, {"columns", {{"steering_rad", "s"},
                                                    {"drive_torque_Nm", nullptr}, {"brake_pressure_Pa", "p"}}}},
                                                   "m", Maneuver::inputColumns(), Maneuver::optionalInputs()));
  CHECK(pressure.at(0.5).brakePressure == 1.5);
  CHECK(errorOf([] {
          Maneuver::fromText("t_s,s,p\n0,0,1\n1,0,-2\n", "p.csv",
                             mbobs::TimeSeriesSource::fromJson(
                                 {{"file", "p.csv"}, {"columns", {{"steering_rad", "s"}, {"brake_pressure_Pa", "p"},
                                                                  {"drive_torque_Nm", nullptr}}}},
                                 "m", Maneuver::inputColumns(), Maneuver::optionalInputs()));
        }) == "p.csv:3: column p: expected a pressure >= 0 Pa, got -2");
}

TEST_CASE("vehicle: its inputs are the maneuver's, and a log of them every step reads back as a maneuver",
          "[vehicle][maneuver][log]") {
  const std::string maneuver = kHeader + "0,0.02,200,0\n0.02,0.05,240,0\n0.05,-0.01,0,3e5\n0.1,0,0,0\n";
  const std::filesystem::path file = vt::writeTemporary("inputs.csv", maneuver);
  // Through the plugin (guarded), with a torque bias: the inputs are the maneuver as given.
  auto& registry = mbobs::PluginRegistry::instance();
  auto model = registry.createModel("vehicle", {{"maneuver", file.string()}, {"drive_torque_bias_Nm", 5.0}});
  REQUIRE(model->inputNames() == std::vector<std::string>{"steering_rad", "drive_torque_Nm", "brake_pressure_Pa"});
  const Maneuver m = Maneuver::fromText(maneuver, "inputs.csv");
  Eigen::VectorXd u(3);
  for (const double t : {0.0, 0.01, 0.02, 0.035, 0.2}) {
    model->inputs(t, u);
    CHECK(u[0] == m.at(t).steering);
    CHECK(u[1] == m.at(t).driveTorque);  // no bias
    CHECK(u[2] == m.at(t).brakePressure);
  }
  Eigen::VectorXd wrong(2);
  CHECK(contains(errorOf([&] { model->inputs(0.0, wrong); }), "model 'vehicle' has 3 inputs, asked for 2"));
  // A log as record-log writes it: the inputs at every step of dt = 4 ms, 17 digits, among
  // sensor columns that are mostly empty (a GPS every 5th step) and truth columns.
  const double dt = 0.004;
  std::string log = "t_s,steering_rad,drive_torque_Nm,brake_pressure_Pa,wheel_encoder:wheel_angle_fl/0,gps:chassis/0,true/x\n";
  char cell[40];
  auto put = [&](double x) {
    std::snprintf(cell, sizeof cell, "%.17g", x);
    log += cell;
  };
  for (int k = 0; k <= 25; ++k) {
    const double t = k * dt;
    model->inputs(t, u);
    put(t);
    for (const double x : u) {
      log += ',';
      put(x);
    }
    log += ",0.25,";
    if (k % 5 == 0) put(1.5);
    log += ",3\n";
  }
  const Maneuver replayed = Maneuver::fromText(log, "log.csv");
  CHECK(replayed.size() == 26);
  for (int k = 0; k <= 25; ++k) {
    const double t = k * dt;
    INFO("t = " << t);
    CHECK(replayed.at(t).steering == m.at(t).steering);  // exactly, on every row
    CHECK(replayed.at(t).driveTorque == m.at(t).driveTorque);
    CHECK(replayed.at(t).brakePressure == m.at(t).brakePressure);
    // The log's slope over [t, t + dt] is the maneuver's to round-off where no row of the
    // maneuver (a kink: 0.02 on the grid, 0.05 between two steps) starts inside that step.
    const bool kink = (0.02 >= t - 1e-9 && 0.02 < t + dt - 1e-9) || (0.05 >= t - 1e-9 && 0.05 < t + dt - 1e-9);
    if (!kink) CHECK(replayed.at(t).steeringRate == Approx(m.at(t).steeringRate).margin(1e-9));
  }
  // The log as the model's maneuver file.
  const std::filesystem::path logFile = vt::writeTemporary("inputs-log.csv", log);
  const VehicleModel fromLog = vt::makeModel({{"maneuver", logFile.string()}});
  CHECK(fromLog.maneuver().at(0.048).driveTorque == m.at(0.048).driveTorque);
  // A log without the input columns cannot be the maneuver.
  const std::filesystem::path bare = vt::writeTemporary("bare-log.csv", "t_s,gps:chassis/0\n0,\n0.004,1.5\n");
  CHECK(contains(errorOf([&] { vt::makeModel({{"maneuver", bare.string()}}); }),
                 "bare-log.csv:1: expected a header with the columns t_s,steering_rad,drive_torque_Nm,brake_pressure_Pa "
                 "(any order, other columns allowed); missing 'steering_rad', 'drive_torque_Nm', 'brake_pressure_Pa'"));
}

TEST_CASE("maneuver: strict reading names the file and line", "[vehicle][maneuver]") {
  auto error = [](const std::string& text) { return errorOf([&] { Maneuver::fromText(text, "m.csv"); }); };
  CHECK(contains(error(""), "m.csv: empty maneuver file"));
  CHECK(contains(error("t,steering,torque,pressure\n0,0,0,0\n"), "m.csv:1: expected a header with the columns"));
  CHECK(contains(error("t_s,steering_rad,brake_pressure_Pa\n0,0,0\n"), "missing 'drive_torque_Nm' in"));
  CHECK(contains(error("t_s,steering,torque,brake_pressure_Pa\n0,0,0,0\n"),
                 "missing 'steering_rad', 'drive_torque_Nm'"));
  CHECK(contains(error(kHeader.substr(0, kHeader.size() - 1) + ",t_s\n0,0,0,0,0\n"), "column 't_s' appears twice"));
  CHECK(contains(error(kHeader), "m.csv: the maneuver has a header but no rows"));
  CHECK(contains(error(kHeader + "0,0,0,0\n1,0,0\n"), "m.csv:3: expected 4 cells as in the header, got 3"));
  CHECK(contains(error(kHeader + "0,0,0,0\n1,0,0,0,\n"), "m.csv:3: expected 4 cells as in the header, got 5"));
  CHECK(contains(error(kHeader + "0,0,x,0\n"), "m.csv:2: column drive_torque_Nm: expected a finite number, got \"x\""));
  CHECK(contains(error(kHeader + "0,nan,0,0\n"), "m.csv:2: column steering_rad"));
  CHECK(contains(error(kHeader + "0,0,0,0\n0,0,0,0\n"),
                 "m.csv:3: column t_s: expected a time after t = 0 s (line 2), got 0 again (a repeated instant)"));
  CHECK(contains(error(kHeader + "0,0,0,0\n1,0,0,0\n0.5,0,0,0\n"),
                 "m.csv:4: column t_s: expected a time after t = 1 s (line 3), got 0.5 (time goes backwards)"));
  CHECK(contains(error(kHeader + "0,0,0,0\n1,0,0,1e999\n"), "m.csv:3: column brake_pressure_Pa: expected a finite number, got \"1e999\""));
  CHECK(contains(error("t_s,steering_rad\n"), "m.csv:1: expected a header with the columns t_s,steering_rad,drive_torque_Nm,brake_pressure_Pa (any order, other columns allowed); missing 'drive_torque_Nm', 'brake_pressure_Pa' in \"t_s,steering_rad\""));
  CHECK(contains(error(kHeader + "0,0,0,-1\n"), "m.csv:2: column brake_pressure_Pa: expected a pressure >= 0 Pa, got -1"));
  CHECK(contains(error(kHeader + "0,0,0,0\n\n1,0,0,0\n"), "m.csv:3: blank line inside the table"));
  CHECK(contains(errorOf([] { Maneuver::fromFile("/nonexistent/m.csv"); }), "/nonexistent/m.csv: cannot open"));
}

TEST_CASE("maneuver: a file beyond the CSV reader's limits is refused at the limit", "[vehicle][maneuver]") {
  // Each limit with a maneuver just within it (read) and one just beyond (refused at that line).
  mbobs::CsvLimits limits;
  auto read = [&limits](const std::string& text) {
    std::string outcome;
    const std::string error = errorOf([&] { outcome = std::to_string(Maneuver::fromText(text, "m.csv", limits).size()) + " rows"; });
    return outcome.empty() ? error : outcome;
  };
  const std::string rows = "0,0,0,0\n1,0,0,0\n2,0,0,0\n";
  SECTION("line length") {
    limits.maxLineBytes = 60;  // the header is 50 bytes
    CHECK(read(kHeader + rows + "3,0,0," + std::string(54, '0') + "\n") == "4 rows");
    CHECK(read(kHeader + rows + "3,0,0," + std::string(55, '0') + "\n") ==
          "m.csv:5: expected a line of at most 60 bytes, got a longer one (is this a CSV table?)");
  }
  SECTION("cells of the header") {
    limits.maxColumns = 5;
    CHECK(read("note," + kHeader + "x,0,0,0,0\n") == "1 rows");
    CHECK(read("a,b," + kHeader + ",,0,0,0,0\n") == "m.csv:1: expected at most 5 columns, got 6");
  }
  SECTION("rows") {
    limits.maxRows = 3;
    CHECK(read(kHeader + rows) == "3 rows");
    CHECK(read(kHeader + rows + "3,0,0,0\n") == "m.csv:5: expected at most 3 rows (the limit of a table), got more");
  }
  SECTION("cells") {
    limits.maxCells = 12;  // 3 rows of 4 cells
    CHECK(read(kHeader + rows) == "3 rows");
    CHECK(read(kHeader + rows + "3,0,0,0\n") ==
          "m.csv:5: expected at most 12 cells (the limit of a table), got more at row 4");
  }
  SECTION("a file, with the defaults") {
    const std::string file = vt::writeTemporary("long-line.csv", kHeader + rows + "3,0,0," + std::string(65536, '0') + "\n");
    CHECK(errorOf([&] { Maneuver::fromFile(file); }) ==
          file + ":5: expected a line of at most 65536 bytes, got a longer one (is this a CSV table?)");
  }
}

TEST_CASE("vehicle: JSON parameter errors name the key", "[vehicle][parameters]") {
  auto error = [](const nlohmann::json& j) { return errorOf([&] { vt::makeModel(j); }); };
  CHECK(contains(error({{"chassis_mass", 400}}), "unknown key 'chassis_mass'; did you mean 'chassis_mass_kg'?"));
  CHECK(contains(error({{"chassis_mass_kg", -1}}), "chassis_mass_kg: expected a positive number"));
  CHECK(contains(error({{"chassis_mass_kg", "heavy"}}), "chassis_mass_kg: expected a number"));
  CHECK(contains(error({{"chassis_inertia_kg_m2", {100, 200}}}), "chassis_inertia_kg_m2: expected 3 numbers"));
  CHECK(contains(error({{"chassis_inertia_kg_m2", {10, 200, 400}}}), "triangle inequalities"));
  CHECK(contains(error({{"chassis_inertia_products_kg_m2", {0, 300, 0}}}), "not positive definite"));
  CHECK(contains(error({{"cg_to_front_axle_m", 2.5}}), "cg_to_front_axle_m: expected less than the wheelbase"));
  CHECK(contains(error({{"track_m", {1.3, 1.3, 1.3}}}), "track_m: expected a number or [front, rear]"));
  CHECK(contains(error({{"suspension_damping_N_s_m", {2000, -5}}}), "suspension_damping_N_s_m: expected non-negative"));
  CHECK(contains(error({{"brake_front_share", 1.5}}), "brake_front_share: expected a fraction"));
  CHECK(contains(error({{"ackermann", 12}}), "ackermann: expected 0 (parallel) to 10"));
  CHECK(contains(error({{"ackermann", -1}}), "ackermann: expected a non-negative"));
  CHECK(contains(error({{"tyre", {{"type", "magic_formla"}}}}), "did you mean 'magic_formula'?"));
  CHECK(contains(error({{"tyre", {{"pKy1_1_rad", -3}}}}), "pKy1_1_rad"));
  CHECK(contains(error({{"tyre", 3}}), "tyre: expected an object"));
  CHECK(contains(error({{"terrain", {{"type", "hill"}}}}), "unknown terrain type 'hill'"));
  CHECK(contains(error({{"maneuver", ""}}), "maneuver: expected a file name"));
  CHECK(contains(error({{"maneuver", "/nonexistent/m.csv"}}), "/nonexistent/m.csv: cannot open"));
  const std::string bad = vt::writeTemporary("bad-maneuver.csv", kHeader + "0,0,0,0\n1,0,zero,0\n");
  CHECK(contains(error({{"maneuver", bad}}), "bad-maneuver.csv:3: column drive_torque_Nm"));
}

TEST_CASE("vehicle: relative file names are resolved against base_directory", "[vehicle][parameters]") {
  const std::filesystem::path file = vt::writeTemporary("relative.csv", kHeader + "0,0.05,0,0\n");
  const VehicleModel model = vt::makeModel(
      {{"maneuver", "relative.csv"}, {"base_directory", file.parent_path().string()}});
  CHECK(model.maneuver().at(0.0).steering == 0.05);
  CHECK(model.parameters()["maneuver"] == "relative.csv");
  // The car park mesh of configs/terrain, by a relative name.
  const VehicleModel onMesh = vt::makeModel(
      {{"terrain", {{"type", "mesh"}, {"survey", "carpark-survey.csv"}}},
       {"base_directory", std::string(MBOBS_VEHICLE_SOURCE_DIR) + "/configs/terrain"}});
  CHECK(onMesh.terrain().kind() == "mesh");
  // Its static pose sits on the sloped, crowned ground: every tyre loaded.
  mbobs::Kinematics kinematics(onMesh);
  const auto s = mbobs::initialState(onMesh, kinematics);
  for (int k = 0; k < 4; ++k) CHECK(onMesh.cornerState(k, s.q, s.qp).load_N > 900.0);
  CHECK(s.qpp.segment<3>(L::r0 + 0).norm() < 0.5);  // no big bounce (only the creep down the 1.5 % grade)
}

TEST_CASE("vehicle: the plugin loads by name", "[vehicle][plugin]") {
  auto& registry = mbobs::PluginRegistry::instance();
  auto model = registry.createModel("vehicle", {{"initial_speed_m_s", 4.0}, {"chassis_mass_kg", 480.0}});
  REQUIRE(model);
  CHECK(model->name() == "vehicle");
  CHECK(model->coordinateCount() == 47);
  CHECK(model->constraintCount() == 33);
  CHECK(model->hasSparseStructure());
  CHECK(model->hasDrivingConstraints());
  CHECK(model->parameters()["chassis_mass_kg"] == 480.0);
  CHECK(model->spatialBody("chassis").zAxisIndex == L::w);
  CHECK(model->outputNames().size() == 35);
  CHECK(model->initialIndependentVelocity()[0] == Approx(4.0));
  CHECK_THROWS_AS(registry.createModel("vehicle", {{"chassis_mass_kg", 0}}), mbobs::Error);
}

TEST_CASE("vehicle: model errors change what they name and refuse what has no meaning here", "[vehicle][errors]") {
  const VehicleModel model = vt::makeModel({{"initial_yaw_rad", 0.3}});
  using Kind = mbobs::ModelErrors::Kind;
  auto with = [&](std::vector<Kind> kinds, double scale) {
    mbobs::ModelErrors e;
    e.kinds = std::move(kinds);
    e.scale = scale;
    return model.withErrors(e);
  };
  const auto p0 = model.parameters();
  auto p = with({Kind::gravity}, 1.0)->parameters();
  CHECK(p["gravity_m_s2"].get<double>() == Approx(-8.81));
  p = with({Kind::mass}, 2.0)->parameters();
  CHECK(p["chassis_mass_kg"].get<double>() == Approx(450.0 * 1.2));
  p = with({Kind::initialPosition}, 1.0)->parameters();
  CHECK(p["initial_position_m"][0].get<double>() == Approx(1.0));
  CHECK(p["initial_position_m"][1].get<double>() == Approx(1.0));
  CHECK(p["initial_yaw_rad"].get<double>() == Approx(0.35));
  p = with({Kind::initialVelocity}, 0.5)->parameters();
  CHECK(p["initial_speed_m_s"].get<double>() == Approx(5.5));
  p = with({Kind::dampingRemoved}, 0.5)->parameters();
  CHECK(p["suspension_damping_N_s_m"][0].get<double>() == Approx(1250.0));
  p = with({Kind::dampingAdded}, 1.0)->parameters();
  CHECK(p["suspension_damping_N_s_m"][1].get<double>() == Approx(2750.0));
  // The rest is unchanged, and the copy shares nothing mutable.
  auto copy = with({Kind::gravity}, 1.0)->parameters();
  copy["gravity_m_s2"] = p0["gravity_m_s2"];
  CHECK(copy == p0);
  CHECK_THROWS_AS(with({Kind::barLength}, 1.0), mbobs::InputError);
  CHECK_THROWS_AS(with({Kind::constantTorque}, 1.0), mbobs::InputError);
  CHECK_THROWS_AS(with({Kind::dampingRemoved}, 2.0), mbobs::InputError);
}

TEST_CASE("vehicle: outputs", "[vehicle][outputs]") {
  const VehicleModel model = vt::makeModel({{"maneuver", vt::testManeuver()}});
  const auto names = model.outputNames();
  REQUIRE(names.size() == 35);
  CHECK(names[0] == "speed_m_s");
  CHECK(names[1] == "yaw_rate_rad_s");
  CHECK(names[2] == "sideslip_rad");
  CHECK(names[4] == "lateral_acceleration_m_s2");
  CHECK(names[7] == "suspension_fl_m");
  CHECK(names[11] == "tyre_load_fl_N");
  CHECK(names[15] == "wheel_speed_fl_rad_s");
  CHECK(names[19] == "longitudinal_slip_fl");
  CHECK(std::find(names.begin(), names.end(), "tyre_load_rr_N") != names.end());
  std::mt19937 rng(2);
  const auto s = vt::randomState(model, rng, 1.2);
  Eigen::VectorXd out(35);
  model.outputs(s.q, s.qp, s.qpp, s.t, out);
  CHECK(out[0] == Approx(std::hypot(s.qp[0], s.qp[1])));
  CHECK(out[1] == Approx(s.qp.segment<3>(L::u).dot(s.q.segment<3>(L::v))));
  // Sideslip: the velocity's angle from the heading, positive to the left.
  const double heading = std::atan2(s.q[L::u + 1], s.q[L::u]);
  const Eigen::Vector2d lateral(-std::sin(heading), std::cos(heading)), forward(std::cos(heading), std::sin(heading));
  CHECK(out[2] == Approx(std::atan2(s.qp.head<2>().dot(lateral), s.qp.head<2>().dot(forward))).margin(1e-12));
  for (int k = 0; k < 4; ++k) {
    const auto c = model.cornerState(k, s.q, s.qp);
    CHECK(out[7 + k] == s.q[L::travel(k)]);
    CHECK(out[11 + k] == c.load_N);
    CHECK(out[15 + k] == Approx(s.qp[L::wheelAngle(k)] + s.qp.segment<3>(L::w).dot(
                                    Eigen::Vector3d(s.q.segment<3>(L::axis(k))).cross(Eigen::Vector3d(s.q.segment<3>(L::w))))));
  }
  Eigen::VectorXd wrong(3);
  CHECK_THROWS_AS(model.outputs(s.q, s.qp, s.qpp, s.t, wrong), mbobs::InputError);
}

TEST_CASE("vehicle: configs/vehicles/buggy.json holds the defaults", "[vehicle][parameters]") {
  std::ifstream in(std::string(MBOBS_VEHICLE_SOURCE_DIR) + "/configs/vehicles/buggy.json");
  REQUIRE(in);
  const nlohmann::json file = nlohmann::json::parse(in);
  const VehicleModel fromFile = vt::makeModel(file);
  const VehicleModel defaults = vt::makeModel();
  CHECK(fromFile.parameters() == defaults.parameters());
  // Every parameter is in the file (so a "truth_parameters" object can override any of them).
  const nlohmann::json parameters = defaults.parameters();
  for (const auto& item : parameters.items()) CHECK(file.contains(item.key()));
}
