// errorEKF skips R and ∂q̇/∂z at the steps whose readings see only independent coordinates (the
// wheel Hall sensors between GPS fixes): H is then the sensors' own independent columns. The
// same filter with every sensor made to see a dependent coordinate (by a Jacobian entry of
// 1e-300, far below any other term) takes the full path at every step; the estimates must agree.
#include <cmath>
#include <memory>

#include <catch2/catch.hpp>

#include "car_park_scenario.hpp"

namespace {

// `inner` with one Jacobian entry of a dependent coordinate set to 1e-300 on its first channel.
class SeesDependentCoordinate final : public mbobs::Sensor {
public:
  SeesDependentCoordinate(const mbobs::Sensor& inner, int dependentCoordinate)
      : Sensor(inner.noiseStd(), inner.samplePeriod()), inner_(inner), dependent_(dependentCoordinate) {}
  std::string name() const override { return inner_.name(); }
  int dimension() const override { return inner_.dimension(); }
  std::string unit() const override { return inner_.unit(); }
  void measure(mbobs::ConstVectorRef q, mbobs::ConstVectorRef qp, mbobs::ConstVectorRef qpp,
               mbobs::VectorRef y) const override {
    inner_.measure(q, qp, qpp, y);
  }
  void jacobians(mbobs::ConstVectorRef q, mbobs::ConstVectorRef qp, mbobs::ConstVectorRef qpp, mbobs::MatrixRef hq,
                 mbobs::MatrixRef hqp, mbobs::MatrixRef hqpp) const override {
    inner_.jacobians(q, qp, qpp, hq, hqp, hqpp);
    if (hq(0, dependent_) == 0.0) hq(0, dependent_) = 1e-300;
  }
  bool dependsOnAcceleration() const override { return inner_.dependsOnAcceleration(); }
  bool readsAt(double t) const override { return inner_.readsAt(t); }
  void innovation(mbobs::ConstVectorRef measured, mbobs::ConstVectorRef predicted, mbobs::VectorRef nu) const override {
    inner_.innovation(measured, predicted, nu);
  }

private:
  const mbobs::Sensor& inner_;
  int dependent_;
};
}  // namespace

TEST_CASE("vehicle observer: readings of independent coordinates alone give errorEKF the estimate of the full "
          "kinematic derivatives",
          "[vehicle][observer][errorEKF]") {
  auto e = mbobs::runner::readExperimentFile(std::string(MBOBS_TEST_SOURCE_DIR) + "/configs/vehicle-parking-lot.json");
  e.duration = 1.0;
  REQUIRE(e.filters[0].plugin == "errorEKF");
  const int set = 0;  // Hall + GPS
  const mbobs_test::CarParkScenario scenario(e, set);
  const auto& factory = *scenario.factory;
  const auto& bad = scenario.model;
  const auto& readings = scenario.readings;
  const auto& sensors = scenario.sensors;
  const int dependent = bad->dependentIndices().front();
  mbobs::SensorSet everyStepFull;
  for (std::size_t i = 0; i < sensors.size(); ++i)
    everyStepFull.add(std::make_unique<SeesDependentCoordinate>(sensors[i], dependent));

  auto shortcut = factory.filter(0);
  auto full = factory.filter(0);
  // Linearised afresh at every step that needs it (the shipped configuration keeps the rows of
  // readings that need it for 25 steps, which would hide the full path's work here).
  auto setup = factory.filterSetup(*bad, sensors, 0, set);
  setup.parameters["linearisation_refresh_steps"] = 1;
  shortcut->initialize(setup);
  setup.sensors = &everyStepFull;
  full->initialize(setup);
  double largest = 0.0, correction = 0.0;
  for (std::size_t i = 0; i < readings.size(); ++i) {
    const Eigen::VectorXd before = shortcut->estimate().q;
    shortcut->step(readings[i]);
    full->step(readings[i]);
    largest = std::max(largest, (shortcut->estimate().q - full->estimate().q).cwiseAbs().maxCoeff());
    correction = std::max(correction, (shortcut->estimate().q - before).cwiseAbs().maxCoeff());
  }
  WARN("errorEKF with and without the independent-readings shortcut over " << e.duration
                                                                            << " s: largest coordinate difference "
                                                                            << largest << " (largest step " << correction << ")");
  CHECK(correction > 1e-3);  // the filter did move the state
  CHECK(largest < 1e-9);
}
