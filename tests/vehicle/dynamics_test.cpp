// The vehicle under ALI3-P at Δt = 4 ms: energy conservation without dissipation, static
// equilibrium at the computed ride height, coast-down by rolling resistance and drag, the
// steady-turn yaw rate of the bicycle model, dense and sparse paths, and the Newton iteration
// counts with the exact (dense) and symmetrized (sparse) tangents.
#include <catch2/catch.hpp>

#include <cmath>
#include <utility>
#include <filesystem>

#include "support/forwarding_model.hpp"
#include "mbobs/dynamics.hpp"
#include "mbobs/kinematics.hpp"
#include "mbobs/simulation.hpp"
#include "support.hpp"
#include "tyre/magic_formula.hpp"

namespace {

namespace L = mbobs::vehicle::layout;
using mbobs::vehicle::VehicleModel;
constexpr double kDt = 0.004;

mbobs::State initial(const mbobs::Model& model) {
  mbobs::Kinematics kinematics(model);
  return mbobs::initialState(model, kinematics);
}

std::unique_ptr<mbobs::TimeStepper> ali3p(const mbobs::Model& model, mbobs::LinearSolverChoice solver,
                                          bool startFromGivenAcceleration = false,
                                          mbobs::Ali3pOptions::SparseTangent tangent = mbobs::Ali3pOptions::SparseTangent::automatic) {
  mbobs::Ali3pOptions options;
  options.linearSolver = solver;
  options.startFromGivenAcceleration = startFromGivenAcceleration;
  options.sparseTangent = tangent;
  return mbobs::makeAli3p(model, options);
}

std::string maneuverFile(const std::string& name) {
  return (std::filesystem::path(MBOBS_VEHICLE_SOURCE_DIR) / "configs" / "maneuvers" / name).string();
}

double speedOf(const Eigen::VectorXd& qp) { return std::hypot(qp[L::r0], qp[L::r0 + 1]); }

// The vehicle with K and C replaced by their symmetric parts and no sparse structure: what the
// sparse path's Cholesky tangent solves, on the dense path.
class SymmetrizedVehicle final : public mbobs_test::ForwardingModel {
public:
  explicit SymmetrizedVehicle(const VehicleModel& m) : ForwardingModel(m) {}
  std::string name() const override { return "vehicle-symmetrized"; }
  bool hasSparseStructure() const override { return false; }
  bool hasSymmetricForceJacobians() const override { return true; }
  void forceJacobians(mbobs::ConstVectorRef q, mbobs::ConstVectorRef qp, double t, mbobs::MatrixRef K,
                      mbobs::MatrixRef C) const override {
    inner().forceJacobians(q, qp, t, K, C);
    const Eigen::MatrixXd Ks = 0.5 * (K + K.transpose()), Cs = 0.5 * (C + C.transpose());
    K = Ks;
    C = Cs;
  }
};

struct Run {
  std::vector<mbobs::State> states;
  double meanIterations = 0.0;
  int maxIterations = 0;
  int nonConverged = 0;
};

Run run(const mbobs::Model& model, mbobs::TimeStepper& stepper, mbobs::State s, double duration) {
  Run out;
  stepper.reset();
  out.states.push_back(s);
  const int steps = static_cast<int>(std::lround(duration / kDt));
  long total = 0;
  for (int i = 0; i < steps; ++i) {
    const auto report = stepper.step(s, kDt);
    total += report.iterations;
    out.maxIterations = std::max(out.maxIterations, report.iterations);
    if (!report.converged) ++out.nonConverged;
    out.states.push_back(s);
  }
  (void)model;
  out.meanIterations = static_cast<double>(total) / steps;
  return out;
}

}  // namespace

TEST_CASE("vehicle: without dissipation ALI3-P conserves the mechanical energy", "[vehicle][dynamics]") {
  // Frictionless tyres, no dampers, no rolling resistance or drag, no inputs, rolling at 3 m/s.
  // (a) pressed 3 mm into the ground and given a pitch and a roll rate: it bounces, the tyres
  //     stay (mostly) loaded; (b) dropped from 3 cm: wheel hop, contact lost and regained. The
  //     energy error of the integrator must be small and shrink with Δt (the model itself is
  //     conservative: the error is the trapezoidal rule's, mostly at the contact onsets).
  const VehicleModel model = vt::makeModel({{"tyre", {{"type", "frictionless"}}},
                                            {"tyre_radial_damping_N_s_m", 0.0},
                                            {"suspension_damping_N_s_m", 0.0},
                                            {"rolling_resistance_coefficient", 0.0},
                                            {"air_density_kg_m3", 0.0},
                                            {"initial_speed_m_s", 3.0}});
  const mbobs::State rest = initial(model);
  const double E_rest = model.kineticEnergy(rest.q, rest.qp) + model.potentialEnergy(rest.q);
  for (double lift : {-0.003, 0.03}) {
    mbobs::State s = rest;
    Eigen::VectorXd z = s.q(model.independentIndices());
    z[2] += lift;
    s.q = vt::poseFromIndependent(model, z, 0.0);
    Eigen::VectorXd zp = s.qp(model.independentIndices());
    zp[4] = 0.2;   // pitch rate
    zp[5] = -0.3;  // roll rate
    mbobs::Kinematics kinematics(model);
    kinematics.setConfiguration(s.q);
    kinematics.solveVelocity(zp, s.qp);
    mbobs::makeMatrixR(model)->accelerations(s.q, s.qp, 0.0, s.qpp);
    const double E0 = model.kineticEnergy(s.q, s.qp) + model.potentialEnergy(s.q);
    const double excess = E0 - E_rest;  // the energy of the bouncing
    double errors[2] = {0.0, 0.0};
    const double steps[2] = {kDt, kDt / 4.0};
    for (int i = 0; i < 2; ++i)
      for (auto solver : {mbobs::LinearSolverChoice::dense, mbobs::LinearSolverChoice::sparse}) {
        mbobs::Ali3pOptions options;
        options.linearSolver = solver;
        options.startFromGivenAcceleration = true;
        auto stepper = mbobs::makeAli3p(model, options);
        mbobs::State x = s;
        double worst = 0.0, lowest = 1e9;
        for (int k = 0; k < static_cast<int>(std::lround(3.0 / steps[i])); ++k) {
          REQUIRE(stepper->step(x, steps[i]).converged);
          worst = std::max(worst, std::abs(model.kineticEnergy(x.q, x.qp) + model.potentialEnergy(x.q) - E0));
          lowest = std::min(lowest, x.q[L::r0 + 2]);
        }
        CHECK(lowest < rest.q[L::r0 + 2] - 0.003);  // it did bounce
        errors[i] = std::max(errors[i], worst);
      }
    WARN("energy (lift " << lift << " m, bouncing energy " << excess << " J, E0 = " << E0
                         << " J): max |E - E0| over 3 s = " << errors[0] << " J at dt = 4 ms, " << errors[1]
                         << " J at 1 ms");
    // Stated tolerances: 1 % of the bouncing energy in contact, 10 % with wheel hop at 4 ms (the
    // trapezoidal rule across the contact onsets), and at least first-order convergence.
    CHECK(errors[0] < (lift < 0.0 ? 0.01 : 0.1) * excess);
    CHECK(errors[1] < errors[0] / 4.0);
  }
}

TEST_CASE("vehicle: in the air, spinning and tumbling, the energy is conserved", "[vehicle][dynamics]") {
  // No gravity, 3 m above the ground: the preloaded springs push the wheels out and the
  // travels oscillate, the chassis tumbles with the wheels spinning (gyroscopic coupling through
  // the inertia forces Q_v). A smooth problem: ALI3-P's energy error is tiny (stated: 1e-5 of the
  // total) and second order.
  const VehicleModel model = vt::makeModel({{"gravity_m_s2", 0.0},
                                            {"suspension_preload_N", 1000.0},  // (the default follows g)
                                            {"suspension_damping_N_s_m", 0.0},
                                            {"air_density_kg_m3", 0.0},
                                            {"initial_speed_m_s", 3.0}});
  mbobs::State s = initial(model);
  Eigen::VectorXd z = s.q(model.independentIndices());
  z[2] += 3.0;
  for (int k = 0; k < 4; ++k) z[6 + k] = 0.0;  // springs compressed by their preload
  s.q = vt::poseFromIndependent(model, z, 0.0);
  Eigen::VectorXd zp = s.qp(model.independentIndices());
  zp[3] = 0.5;   // yaw rate
  zp[4] = 0.4;   // pitch rate
  zp[5] = -0.6;  // roll rate
  zp[10] = 40.0; // one wheel spinning fast
  mbobs::Kinematics kinematics(model);
  kinematics.setConfiguration(s.q);
  kinematics.solveVelocity(zp, s.qp);
  mbobs::makeMatrixR(model)->accelerations(s.q, s.qp, 0.0, s.qpp);
  const double E0 = model.kineticEnergy(s.q, s.qp) + model.potentialEnergy(s.q);
  double errors[2] = {0.0, 0.0};
  const double steps[2] = {kDt, kDt / 2.0};
  double travel = 0.0;
  for (int i = 0; i < 2; ++i) {
    mbobs::Ali3pOptions options;
    options.startFromGivenAcceleration = true;
    auto stepper = mbobs::makeAli3p(model, options);
    mbobs::State x = s;
    for (int k = 0; k < static_cast<int>(std::lround(3.0 / steps[i])); ++k) {
      REQUIRE(stepper->step(x, steps[i]).converged);
      errors[i] = std::max(errors[i], std::abs(model.kineticEnergy(x.q, x.qp) + model.potentialEnergy(x.q) - E0));
      travel = std::max(travel, x.q[L::travel(0)]);
      for (int c = 0; c < 4; ++c) REQUIRE(model.cornerState(c, x.q, x.qp).deflection_m < 0.0);
    }
  }
  WARN("energy in the air: E0 = " << E0 << " J, max |E - E0| over 3 s = " << errors[0] << " J at 4 ms, "
                                  << errors[1] << " J at 2 ms; travel up to " << travel << " m");
  CHECK(travel > 0.05);
  CHECK(errors[0] < 1e-5 * E0);
  CHECK(errors[1] < errors[0] / 3.0);  // second order: 4 in the limit
}

TEST_CASE("vehicle: standing on a plane it stays at the computed ride height", "[vehicle][dynamics]") {
  const VehicleModel model = vt::makeModel({{"initial_speed_m_s", 0.0}});
  const auto& p = model.vehicleParameters();
  const mbobs::State s0 = initial(model);
  // The computed pose: every wheel centre near the loaded radius, the chassis pitched by the
  // difference of the front and rear tyre deflections, (almost) no travel; the geometric first
  // guess is within 1e-4 of it, the refinement (static equilibrium) makes it exact.
  const Eigen::VectorXd geometric = model.geometricPose();
  CHECK((geometric - s0.q).cwiseAbs().maxCoeff() < 1e-4);
  for (int k = 0; k < 4; ++k) {
    CHECK(s0.q[L::centre(k) + 2] == Approx(p.radius(k < 2 ? 0 : 1) - model.staticDeflection(k)).margin(1e-5));
    CHECK(std::abs(s0.q[L::travel(k)]) < 1e-4);
  }
  CHECK(s0.q[L::pitch] ==
        Approx(std::asin((model.staticDeflection(0) - model.staticDeflection(2)) / p.wheelbase)).margin(1e-4));
  CHECK(s0.q[L::roll] == Approx(0.0).margin(1e-12));
  CHECK(s0.qpp.cwiseAbs().maxCoeff() < 1e-8);
  auto stepper = ali3p(model, mbobs::LinearSolverChoice::automatic);
  const Run r = run(model, *stepper, s0, 2.0);
  CHECK(r.nonConverged == 0);
  double drift = 0.0;
  for (const auto& x : r.states) drift = std::max(drift, (x.q - s0.q).cwiseAbs().maxCoeff());
  WARN("static: max |q - q0| over 2 s = " << drift);
  CHECK(drift < 1e-8);
  const auto& end = r.states.back();
  const double g = 9.81;
  double total = 0.0, front = 0.0;
  for (int k = 0; k < 4; ++k) {
    const double load = model.cornerState(k, end.q, end.qp).load_N;
    total += load;
    if (k < 2) front += load;
  }
  CHECK(total == Approx(model.totalMass() * g).epsilon(1e-6));
  // The chassis' weight splits by the horizontal distances of its centre of mass to the axles
  // (the wheel centres: the pitch moves them by h_z sin θ against the nominal a, b).
  const double xFront = 0.5 * (end.q[L::centre(0)] + end.q[L::centre(1)]) - end.q[L::r0];
  const double xRear = 0.5 * (end.q[L::centre(2)] + end.q[L::centre(3)]) - end.q[L::r0];
  const double frontShare = (p.chassisMass * -xRear / (xFront - xRear) + 2.0 * p.wheelMass) / model.totalMass();
  CHECK(front / total == Approx(frontShare).epsilon(1e-8));
  CHECK(front / total == Approx((p.chassisMass * p.cgToRearAxle() / p.wheelbase + 2.0 * p.wheelMass) /
                                model.totalMass()).epsilon(1e-3));
}

TEST_CASE("vehicle: coasting in a straight line it slows by rolling resistance and drag", "[vehicle][dynamics]") {
  const VehicleModel model = vt::makeModel({{"initial_speed_m_s", 10.0}});
  const auto& p = model.vehicleParameters();
  auto stepper = ali3p(model, mbobs::LinearSolverChoice::automatic);
  const Run r = run(model, *stepper, initial(model), 3.0);
  CHECK(r.nonConverged == 0);
  const auto& a = r.states[250];   // t = 1 s, after the start transient
  const auto& b = r.states[750];   // t = 3 s
  const double measured = (speedOf(a.qp) - speedOf(b.qp)) / 2.0;
  // Prediction: F = Σ f_r Fz R / r_loaded + ½ρ C_d A v², on the mass with the wheels' spin
  // inertia (I_s/r² each), v² averaged over the interval.
  double rolling = 0.0, spinMass = 0.0;
  for (int k = 0; k < 4; ++k) {
    const double r0 = p.radius(k < 2 ? 0 : 1) - model.staticDeflection(k);
    rolling += p.rollingResistance * model.staticLoad(k) * p.radius(k < 2 ? 0 : 1) / r0;
    spinMass += p.wheelSpinInertia / (r0 * r0);
  }
  double meanSquare = 0.0;
  for (int i = 250; i <= 750; ++i) meanSquare += speedOf(r.states[static_cast<std::size_t>(i)].qp) *
                                                 speedOf(r.states[static_cast<std::size_t>(i)].qp) / 501.0;
  const double drag = 0.5 * p.airDensity * p.dragCoefficient * p.frontalArea * meanSquare;
  const double predicted = (rolling + drag) / (model.totalMass() + spinMass);
  WARN("coast-down: " << measured << " m/s² measured, " << predicted << " predicted");
  CHECK(measured == Approx(predicted).epsilon(0.01));
  CHECK(std::abs(b.q[L::r0 + 1]) < 1e-6);  // straight
}

TEST_CASE("vehicle: the longitudinal feed-forward gives the measured acceleration, driving and braking",
          "[vehicle][dynamics][feedforward]") {
  // Without resistances the feed-forward's torques ask the tyres for exactly m_eq a_x: a log of
  // +2 m/s² for 2 s, then −4 m/s², gives those accelerations once the slips have settled.
  const std::filesystem::path log = vt::writeTemporary(
      "feedforward.csv", "time,ax,steer\n10,2,0\n12,2,0\n12.001,-4,0\n20,-4,0\n");
  for (const double frontDrive : {0.0, 0.5}) {
    const VehicleModel model = vt::makeModel(
        {{"initial_speed_m_s", 15.0}, {"rolling_resistance_coefficient", 0.0}, {"drag_coefficient", 0.0},
         {"drive_front_share", frontDrive},
         {"maneuver", {{"file", log.string()}, {"time_column", "time"}, {"time_origin_s", 10.0},
                       {"columns", {{"steering_rad", "steer"}, {"drive_torque_Nm", nullptr},
                                    {"brake_pressure_Pa", nullptr}, {"longitudinal_acceleration_m_s2", "ax"}}}}}});
    REQUIRE(model.inputNames().back() == "longitudinal_acceleration_m_s2");
    Eigen::VectorXd u(4);
    model.inputs(1.0, u);
    CHECK(u[3] == 2.0);
    auto stepper = ali3p(model, mbobs::LinearSolverChoice::automatic);
    const Run r = run(model, *stepper, initial(model), 3.0);
    CHECK(r.nonConverged == 0);
    const double driving = (speedOf(r.states[450].qp) - speedOf(r.states[250].qp)) / 0.8;   // 1.0 to 1.8 s
    const double braking = (speedOf(r.states[725].qp) - speedOf(r.states[575].qp)) / 0.6;   // 2.3 to 2.9 s
    WARN("feed-forward, front drive share " << frontDrive << ": " << driving << " and " << braking << " m/s²");
    CHECK(driving == Approx(2.0).epsilon(0.01));
    CHECK(braking == Approx(-4.0).epsilon(0.01));
  }
}

TEST_CASE("vehicle: the feed-forward's slip limit keeps a wheel from locking under a demand beyond friction",
          "[vehicle][dynamics][feedforward]") {
  // A log asking for −14 m/s², beyond what the default tyres (μx 1) give: without a limit the
  // feed-forward's brake torques lock the wheels; with feedforward_slip_limit 0.1 every wheel's
  // slip stays inside the fade band (above −0.2) and the car still brakes near the tyres' peak.
  const std::filesystem::path log =
      vt::writeTemporary("feedforward-lock.csv", "time,ax,steer\n0,-14,0\n10,-14,0\n");
  auto brake = [&](double limit, double& slowest, double& deceleration) {
    const VehicleModel model = vt::makeModel(
        {{"initial_speed_m_s", 25.0}, {"drag_coefficient", 0.0}, {"feedforward_slip_limit", limit},
         {"maneuver", {{"file", log.string()}, {"time_column", "time"},
                       {"columns", {{"steering_rad", "steer"}, {"drive_torque_Nm", nullptr},
                                    {"brake_pressure_Pa", nullptr}, {"longitudinal_acceleration_m_s2", "ax"}}}}}});
    auto stepper = ali3p(model, mbobs::LinearSolverChoice::automatic);
    const Run r = run(model, *stepper, initial(model), 1.2);
    CHECK(r.nonConverged == 0);
    slowest = 0.0;
    for (std::size_t i = 100; i < r.states.size(); ++i)
      for (int k = 0; k < 4; ++k)
        slowest = std::min(slowest, model.cornerState(k, r.states[i].q, r.states[i].qp).longitudinalSlip);
    deceleration = (speedOf(r.states[100].qp) - speedOf(r.states[300].qp)) / 0.8;  // 0.4 to 1.2 s
  };
  double lockedSlip = 0.0, lockedDeceleration = 0.0, limitedSlip = 0.0, limitedDeceleration = 0.0;
  brake(0.0, lockedSlip, lockedDeceleration);
  brake(0.1, limitedSlip, limitedDeceleration);
  WARN("a demand of 14 m/s²: slip " << lockedSlip << ", " << lockedDeceleration << " m/s² without a limit; "
       << limitedSlip << ", " << limitedDeceleration << " m/s² with 0.1");
  CHECK(lockedSlip < -0.5);
  CHECK(limitedSlip > -0.2);
  CHECK(limitedDeceleration > 8.0);
  CHECK(limitedDeceleration > lockedDeceleration);
}

TEST_CASE("vehicle: a steady turn has the yaw rate v·δ/(L + K v²)", "[vehicle][dynamics]") {
  for (double delta : {0.04, -0.04}) {
    // Steering ramped in over 1 s and held; a drive torque that about holds the speed.
    const std::string text = "t_s,steering_rad,drive_torque_Nm,brake_pressure_Pa\n0,0,32,0\n1," +
                             std::to_string(delta) + ",32,0\n8," + std::to_string(delta) + ",32,0\n";
    const VehicleModel model = vt::makeModel(
        {{"maneuver", vt::writeTemporary("steady-turn.csv", text)}, {"initial_speed_m_s", 8.0}});
    const auto& p = model.vehicleParameters();
    auto stepper = ali3p(model, mbobs::LinearSolverChoice::automatic);
    const Run r = run(model, *stepper, initial(model), 7.0);
    CHECK(r.nonConverged == 0);
    // The bicycle model with the total mass and the axles' cornering stiffness at the static loads.
    const auto& tyre = dynamic_cast<const mbobs::vehicle::MagicFormulaTyre&>(model.tyre());
    const double Cf = 2.0 * tyre.corneringStiffness(model.staticLoad(0));
    const double Cr = 2.0 * tyre.corneringStiffness(model.staticLoad(2));
    const double m = model.totalMass(), Lw = p.wheelbase;
    const double shift = 2.0 * p.wheelMass * (p.cgToFrontAxle - p.cgToRearAxle()) / m;  // wheels move the CoM
    const double a = p.cgToFrontAxle - shift, b = p.cgToRearAxle() + shift;
    const double K = m / Lw * (b / Cf - a / Cr);
    const auto& end = r.states.back();
    Eigen::VectorXd out(static_cast<Eigen::Index>(model.outputNames().size()));
    model.outputs(end.q, end.qp, end.qpp, end.t, out);
    const double v = out[0], yawRate = out[1];
    const double expected = v * delta / (Lw + K * v * v);
    WARN("steady turn δ = " << delta << ": yaw rate " << yawRate << " rad/s at " << v << " m/s, bicycle model "
                            << expected << " (K = " << K << " s²/m)");
    CHECK(yawRate == Approx(expected).epsilon(0.05));
    CHECK(v > 7.0);
  }
}

TEST_CASE("vehicle: the sparse path gives the dense trajectory", "[vehicle][dynamics][sparse]") {
  // The sparse path factorizes the vehicle's full (unsymmetric) tangent by LU, as the dense path
  // does; forced to Cholesky it takes the symmetric parts of K and C, as the dense path does on
  // SymmetrizedVehicle. Each pair solves the same equations with the same projections.
  using Tangent = mbobs::Ali3pOptions::SparseTangent;
  const VehicleModel model = vt::makeModel({{"maneuver", vt::testManeuver()}, {"initial_speed_m_s", 6.0}});
  CHECK(mbobs::makeFormulation(model, "ali3p")->name() == "ali3p-sparse");
  CHECK_FALSE(model.hasSymmetricForceJacobians());
  const mbobs::State s0 = initial(model);
  const SymmetrizedVehicle symmetrized(model);
  auto sparseLu = ali3p(model, mbobs::LinearSolverChoice::sparse);
  auto sparseCholesky = ali3p(model, mbobs::LinearSolverChoice::sparse, false, Tangent::cholesky);
  auto denseExact = ali3p(model, mbobs::LinearSolverChoice::dense);
  auto denseSymmetric = ali3p(symmetrized, mbobs::LinearSolverChoice::dense);
  const Run a = run(model, *sparseLu, s0, 2.0);
  const Run b = run(model, *sparseCholesky, s0, 2.0);
  const Run c = run(model, *denseExact, s0, 2.0);
  const Run d = run(symmetrized, *denseSymmetric, s0, 2.0);
  for (const Run* r : {&a, &b, &c, &d}) CHECK(r->nonConverged == 0);
  double exactTangent = 0.0, symmetricTangent = 0.0, betweenTangents = 0.0;
  for (std::size_t i = 0; i < a.states.size(); ++i) {
    exactTangent = std::max(exactTangent, (a.states[i].q - c.states[i].q).cwiseAbs().maxCoeff());
    symmetricTangent = std::max(symmetricTangent, (b.states[i].q - d.states[i].q).cwiseAbs().maxCoeff());
    betweenTangents = std::max(betweenTangents, (a.states[i].q - b.states[i].q).cwiseAbs().maxCoeff());
  }
  WARN("sparse vs dense over 2 s: " << exactTangent << " with the exact tangent (LU), " << symmetricTangent
                                    << " with the symmetrized one (Cholesky); LU vs Cholesky " << betweenTangents
                                    << "; Newton iterations a step " << a.meanIterations << " (LU), " << b.meanIterations
                                    << " (Cholesky)");
  // Same equations, same projections: the iteration tolerances.
  CHECK(exactTangent < 1e-9);
  CHECK(symmetricTangent < 1e-9);
  // The projections' metric W differs by Δt/2·(C − Cᵀ)/2 + ...: a small, bounded difference.
  CHECK(betweenTangents < 1e-4);
}

TEST_CASE("vehicle: the Newton iteration converges in a few iterations on both paths", "[vehicle][dynamics]") {
  using Tangent = mbobs::Ali3pOptions::SparseTangent;
  const VehicleModel model = vt::makeModel({{"maneuver", maneuverFile("slalom.csv")}, {"initial_speed_m_s", 6.0}});
  const mbobs::State s0 = initial(model);
  double sparseLu = 0.0, sparseCholesky = 0.0;
  for (auto [solver, tangent] : {std::pair{mbobs::LinearSolverChoice::dense, Tangent::automatic},
                                 std::pair{mbobs::LinearSolverChoice::sparse, Tangent::automatic},
                                 std::pair{mbobs::LinearSolverChoice::sparse, Tangent::cholesky}}) {
    auto stepper = ali3p(model, solver, false, tangent);
    // t = 0 … 8 s: straight, then the slalom.
    const Run r = run(model, *stepper, s0, 8.0);
    const bool dense = solver == mbobs::LinearSolverChoice::dense;
    WARN((dense ? "dense" : tangent == Tangent::cholesky ? "sparse (Cholesky, symmetrized tangent)" : "sparse (LU)")
         << ": " << r.meanIterations << " Newton iterations per step on average, at most " << r.maxIterations);
    CHECK(r.nonConverged == 0);
    CHECK(r.meanIterations < 6.0);
    CHECK(r.maxIterations <= 12);
    if (!dense) (tangent == Tangent::cholesky ? sparseCholesky : sparseLu) = r.meanIterations;
  }
  // The exact tangent converges quadratically, the symmetrized one only linearly: more
  // iterations (measured here 4.04 against 4.11; on the car-park drive 3.03 against 3.39).
  CHECK(sparseLu < sparseCholesky);
}

TEST_CASE("vehicle: the car-park loop stays inside the car park", "[vehicle][dynamics]") {
  const VehicleModel model =
      vt::makeModel({{"maneuver", maneuverFile("carpark-loop.csv")}, {"initial_speed_m_s", 5.0}});
  auto stepper = mbobs::makeFormulation(model, "ali3p");
  mbobs::State s = initial(model);
  stepper->reset();
  double xMax = 0.0, yMax = 0.0, vMin = 1e9, vMax = 0.0;
  for (int i = 0; i < 15000; ++i) {
    REQUIRE(stepper->step(s, kDt).converged);
    xMax = std::max(xMax, std::abs(s.q[L::r0]));
    yMax = std::max(yMax, std::abs(s.q[L::r0 + 1]));
    if (s.t > 2.0) {
      vMin = std::min(vMin, speedOf(s.qp));
      vMax = std::max(vMax, speedOf(s.qp));
    }
  }
  WARN("car-park loop: |x| <= " << xMax << " m, |y| <= " << yMax << " m, speed " << vMin << " to " << vMax << " m/s");
  CHECK(xMax < 50.0);
  CHECK(yMax < 35.0);
  CHECK(vMin > 4.0);
  CHECK(vMax < 9.0);
}

TEST_CASE("vehicle: a larger ALI3-P penalty gives the same trajectory in fewer Newton iterations",
          "[vehicle][dynamics]") {
  // Each iteration shrinks the constraint-force error by about ‖M‖/(αΔt²/4·σ²(Φq)): with a
  // 480 kg chassis the reference's α = 1e9 leaves a factor of order 0.1 per iteration, 1e10 one
  // of order 0.01 (docs/filters.md, errorEKF "penalty").
  const VehicleModel model = vt::makeModel({{"maneuver", maneuverFile("slalom.csv")}, {"initial_speed_m_s", 6.0}});
  const mbobs::State s0 = initial(model);
  mbobs::Ali3pOptions reference, heavy;
  heavy.penalty = 1e10;
  auto a = mbobs::makeAli3p(model, reference);
  auto b = mbobs::makeAli3p(model, heavy);
  const Run ra = run(model, *a, s0, 8.0);
  const Run rb = run(model, *b, s0, 8.0);
  double difference = 0.0;
  for (std::size_t i = 0; i < ra.states.size(); ++i)
    difference = std::max(difference, (ra.states[i].q - rb.states[i].q).cwiseAbs().maxCoeff());
  WARN("α = 1e9: " << ra.meanIterations << " iterations per step, 1e10: " << rb.meanIterations
                   << "; largest difference in q over 8 s " << difference);
  CHECK(ra.nonConverged == 0);
  CHECK(rb.nonConverged == 0);
  CHECK(difference < 1e-8);
  CHECK(rb.meanIterations < ra.meanIterations - 0.5);
}
