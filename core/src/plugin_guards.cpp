#include "plugin_guards.hpp"

#include <new>

#include <nlohmann/json.hpp>

#include "mbobs/batch_estimator.hpp"
#include "mbobs/error.hpp"

namespace mbobs::detail {

void rethrowFromPlugin(const std::string& plugin, const std::string& context) {
  const std::string prefix = "plugin '" + plugin + "': ";
  const auto prefixed = [&prefix](const char* what) {
    std::string message = what;
    return message.rfind(prefix, 0) == 0 ? message : prefix + message;
  };
  const std::string where = context.empty() ? prefix : prefix + "in " + context + ": ";
  try {
    throw;
  } catch (const PluginError&) {
    throw;
  } catch (const InputError& e) {
    throw InputError(prefixed(e.what()));
  } catch (const NumericalError& e) {
    throw NumericalError(prefixed(e.what()));
  } catch (const std::bad_alloc&) {
    throw;  // memory ran out: not the plugin's bug; the caller names the object it was creating
  } catch (const std::exception& e) {
    throw PluginError(where + e.what());
  } catch (...) {
    throw PluginError(where + "threw an exception that is not a std::exception");
  }
}

namespace {

class GuardedModel final : public Model {
  // Defined first: its deduced return type must be known where the methods below use it.
  template <class F>
  decltype(auto) call(const char* context, F&& f) const {
    return callPlugin(plugin_, context, std::forward<F>(f));
  }

public:
  GuardedModel(std::unique_ptr<Model> inner, std::string plugin)
      : inner_(std::move(inner)), plugin_(std::move(plugin)) {
    // Calls the forwarded coordinateCount/independentIndices, so it is guarded too.
    setDependentIndices();
  }
  ~GuardedModel() override = default;

  std::string name() const override {
    return call("Model::name", [&] { return inner_->name(); });
  }
  int coordinateCount() const override {
    return call("Model::coordinateCount", [&] { return inner_->coordinateCount(); });
  }
  int constraintCount() const override {
    return call("Model::constraintCount", [&] { return inner_->constraintCount(); });
  }
  const std::vector<int>& independentIndices() const override {
    return call("Model::independentIndices",
                [&]() -> const std::vector<int>& { return inner_->independentIndices(); });
  }
  std::vector<std::string> coordinateNames() const override {
    return call("Model::coordinateNames", [&] { return inner_->coordinateNames(); });
  }
  Eigen::VectorXd initialPositionGuess() const override {
    return call("Model::initialPositionGuess", [&] { return inner_->initialPositionGuess(); });
  }
  Eigen::VectorXd initialIndependentVelocity() const override {
    return call("Model::initialIndependentVelocity",
                [&] { return inner_->initialIndependentVelocity(); });
  }
  bool hasConstantMassMatrix() const override {
    return call("Model::hasConstantMassMatrix", [&] { return inner_->hasConstantMassMatrix(); });
  }
  void massMatrix(ConstVectorRef q, MatrixRef M) const override {
    call("Model::massMatrix", [&] { inner_->massMatrix(q, M); });
  }
  void constraints(ConstVectorRef q, VectorRef phi) const override {
    call("Model::constraints", [&] { inner_->constraints(q, phi); });
  }
  void constraintJacobian(ConstVectorRef q, MatrixRef phiq) const override {
    call("Model::constraintJacobian", [&] { inner_->constraintJacobian(q, phiq); });
  }
  void constraintJacobianDot(ConstVectorRef q, ConstVectorRef v, MatrixRef out) const override {
    call("Model::constraintJacobianDot", [&] { inner_->constraintJacobianDot(q, v, out); });
  }
  void constraintJacobianDotTimesVelocity(ConstVectorRef q, ConstVectorRef qp,
                                          VectorRef out) const override {
    call("Model::constraintJacobianDotTimesVelocity",
         [&] { inner_->constraintJacobianDotTimesVelocity(q, qp, out); });
  }
  void velocityTermJacobian(ConstVectorRef q, ConstVectorRef qp, MatrixRef out) const override {
    call("Model::velocityTermJacobian", [&] { inner_->velocityTermJacobian(q, qp, out); });
  }
  void constraintVelocityJacobian(ConstVectorRef q, ConstVectorRef qp,
                                  MatrixRef out) const override {
    call("Model::constraintVelocityJacobian",
         [&] { inner_->constraintVelocityJacobian(q, qp, out); });
  }
  bool hasDrivingConstraints() const override {
    return call("Model::hasDrivingConstraints", [&] { return inner_->hasDrivingConstraints(); });
  }
  void drivingTerms(double t, VectorRef b, VectorRef bDot, VectorRef bDdot) const override {
    call("Model::drivingTerms", [&] { inner_->drivingTerms(t, b, bDot, bDdot); });
  }
  bool hasSymmetricForceJacobians() const override {
    return call("Model::hasSymmetricForceJacobians", [&] { return inner_->hasSymmetricForceJacobians(); });
  }
  bool hasSparseStructure() const override {
    return call("Model::hasSparseStructure", [&] { return inner_->hasSparseStructure(); });
  }
  SparsityPattern constraintJacobianPattern() const override {
    return call("Model::constraintJacobianPattern",
                [&] { return inner_->constraintJacobianPattern(); });
  }
  SparsityPattern massMatrixPattern() const override {
    return call("Model::massMatrixPattern", [&] { return inner_->massMatrixPattern(); });
  }
  SparsityPattern forceJacobianPattern() const override {
    return call("Model::forceJacobianPattern", [&] { return inner_->forceJacobianPattern(); });
  }
  void constraintJacobianValues(ConstVectorRef q, VectorRef values) const override {
    call("Model::constraintJacobianValues", [&] { inner_->constraintJacobianValues(q, values); });
  }
  void constraintJacobianDotValues(ConstVectorRef q, ConstVectorRef v,
                                   VectorRef values) const override {
    call("Model::constraintJacobianDotValues",
         [&] { inner_->constraintJacobianDotValues(q, v, values); });
  }
  void massMatrixValues(ConstVectorRef q, VectorRef values) const override {
    call("Model::massMatrixValues", [&] { inner_->massMatrixValues(q, values); });
  }
  void forceJacobianValues(ConstVectorRef q, ConstVectorRef qp, double t, VectorRef kValues,
                           VectorRef cValues) const override {
    call("Model::forceJacobianValues",
         [&] { inner_->forceJacobianValues(q, qp, t, kValues, cValues); });
  }
  void forces(ConstVectorRef q, ConstVectorRef qp, double t, VectorRef Q) const override {
    call("Model::forces", [&] { inner_->forces(q, qp, t, Q); });
  }
  void forceJacobians(ConstVectorRef q, ConstVectorRef qp, double t, MatrixRef K,
                      MatrixRef C) const override {
    call("Model::forceJacobians", [&] { inner_->forceJacobians(q, qp, t, K, C); });
  }
  double potentialEnergy(ConstVectorRef q) const override {
    return call("Model::potentialEnergy", [&] { return inner_->potentialEnergy(q); });
  }
  std::vector<PlanarBody> planarBodies() const override {
    return call("Model::planarBodies", [&] { return inner_->planarBodies(); });
  }
  std::vector<SpatialBody> spatialBodies() const override {
    return call("Model::spatialBodies", [&] { return inner_->spatialBodies(); });
  }
  std::vector<std::string> inputNames() const override {
    return call("Model::inputNames", [&] { return inner_->inputNames(); });
  }
  void inputs(double t, VectorRef values) const override {
    call("Model::inputs", [&] { inner_->inputs(t, values); });
  }
  std::vector<std::string> outputNames() const override {
    return call("Model::outputNames", [&] { return inner_->outputNames(); });
  }
  void outputs(ConstVectorRef q, ConstVectorRef qp, ConstVectorRef qpp, double t,
               VectorRef values) const override {
    call("Model::outputs", [&] { inner_->outputs(q, qp, qpp, t, values); });
  }
  nlohmann::json parameters() const override {
    return call("Model::parameters", [&] { return inner_->parameters(); });
  }
  std::unique_ptr<Model> withErrors(const ModelErrors& errors) const override {
    auto copy = call("Model::withErrors", [&] { return inner_->withErrors(errors); });
    if (!copy) throw PluginError("plugin '" + plugin_ + "': Model::withErrors returned no model");
    return guardModel(std::move(copy), plugin_);
  }

private:
  std::unique_ptr<Model> inner_;
  std::string plugin_;
};

class GuardedSensor final : public Sensor {
  // Defined first: its deduced return type must be known where the methods below use it.
  template <class F>
  decltype(auto) call(const char* context, F&& f) const {
    return callPlugin(plugin_, context, std::forward<F>(f));
  }

public:
  // The base keeps noiseStd and samplePeriod by value: copy them from the wrapped sensor
  // (the base constructor runs before inner_ takes ownership, while `inner` is still valid).
  GuardedSensor(std::unique_ptr<Sensor> inner, std::string plugin)
      : Sensor(inner->noiseStd(), inner->samplePeriod()),
        inner_(std::move(inner)),
        plugin_(std::move(plugin)) {}
  ~GuardedSensor() override = default;

  std::string name() const override {
    return call("Sensor::name", [&] { return inner_->name(); });
  }
  int dimension() const override {
    return call("Sensor::dimension", [&] { return inner_->dimension(); });
  }
  std::string unit() const override {
    return call("Sensor::unit", [&] { return inner_->unit(); });
  }
  void measure(ConstVectorRef q, ConstVectorRef qp, ConstVectorRef qpp,
               VectorRef y) const override {
    call("Sensor::measure", [&] { inner_->measure(q, qp, qpp, y); });
  }
  void jacobians(ConstVectorRef q, ConstVectorRef qp, ConstVectorRef qpp, MatrixRef hq,
                 MatrixRef hqp, MatrixRef hqpp) const override {
    call("Sensor::jacobians", [&] { inner_->jacobians(q, qp, qpp, hq, hqp, hqpp); });
  }
  bool dependsOnAcceleration() const override {
    return call("Sensor::dependsOnAcceleration",
                [&] { return inner_->dependsOnAcceleration(); });
  }
  bool readsAt(double t) const override {
    return call("Sensor::readsAt", [&] { return inner_->readsAt(t); });
  }
  void finishReading(VectorRef y, Eigen::Ref<Eigen::Array<bool, Eigen::Dynamic, 1>> available) const override {
    call("Sensor::finishReading", [&] { inner_->finishReading(y, available); });
  }
  void innovation(ConstVectorRef measured, ConstVectorRef predicted, VectorRef nu) const override {
    call("Sensor::innovation", [&] { inner_->innovation(measured, predicted, nu); });
  }

private:
  std::unique_ptr<Sensor> inner_;
  std::string plugin_;
};

class GuardedFilter : public Filter {
protected:
  // Defined first: its deduced return type must be known where the methods below use it.
  template <class F>
  decltype(auto) call(const char* context, F&& f) const {
    return callPlugin(plugin_, context, std::forward<F>(f));
  }

public:
  GuardedFilter(std::unique_ptr<Filter> inner, std::string plugin)
      : inner_(std::move(inner)), plugin_(std::move(plugin)) {}
  ~GuardedFilter() override = default;

  std::string name() const override {
    return call("Filter::name", [&] { return inner_->name(); });
  }
  void initialize(const FilterSetup& setup) override {
    call("Filter::initialize", [&] { inner_->initialize(setup); });
  }
  void step(const Measurement& measurement) override {
    call("Filter::step", [&] { inner_->step(measurement); });
  }
  const State& estimate() const override {
    return call("Filter::estimate", [&]() -> const State& { return inner_->estimate(); });
  }
  const Eigen::MatrixXd& covariance() const override {
    return call("Filter::covariance",
                [&]() -> const Eigen::MatrixXd& { return inner_->covariance(); });
  }
  CovarianceLayout layout() const override {
    return call("Filter::layout", [&] { return inner_->layout(); });
  }
  nlohmann::json resolvedParameters() const override {
    return call("Filter::resolvedParameters", [&] { return inner_->resolvedParameters(); });
  }
  FilterHealth health() const override {
    return call("Filter::health", [&] { return inner_->health(); });
  }
  Eigen::VectorXd lastInnovation() const override {
    return call("Filter::lastInnovation", [&] { return inner_->lastInnovation(); });
  }
  double lastNis() const override {
    return call("Filter::lastNis", [&] { return inner_->lastNis(); });
  }
  std::vector<TunableParameter> tunableParameters() const override {
    return call("Filter::tunableParameters", [&] { return inner_->tunableParameters(); });
  }

protected:
  std::unique_ptr<Filter> inner_;
  std::string plugin_;
};

// A batch estimator plugin keeps its BatchEstimator interface through the guard, so that
// runEstimation still finds it.
class GuardedBatchFilter final : public GuardedFilter, public BatchEstimator {
public:
  GuardedBatchFilter(std::unique_ptr<Filter> inner, std::string plugin)
      : GuardedFilter(std::move(inner), std::move(plugin)), batch_(dynamic_cast<BatchEstimator*>(inner_.get())) {}
  void estimateAll(const std::vector<Measurement>& readings) override {
    call("BatchEstimator::estimateAll", [&] { batch_->estimateAll(readings); });
  }

private:
  BatchEstimator* batch_;
};

}  // namespace

std::unique_ptr<Model> guardModel(std::unique_ptr<Model> model, std::string plugin) {
  return std::make_unique<GuardedModel>(std::move(model), std::move(plugin));
}
std::unique_ptr<Sensor> guardSensor(std::unique_ptr<Sensor> sensor, std::string plugin) {
  return std::make_unique<GuardedSensor>(std::move(sensor), std::move(plugin));
}
std::unique_ptr<Filter> guardFilter(std::unique_ptr<Filter> filter, std::string plugin) {
  if (dynamic_cast<BatchEstimator*>(filter.get()))
    return std::make_unique<GuardedBatchFilter>(std::move(filter), std::move(plugin));
  return std::make_unique<GuardedFilter>(std::move(filter), std::move(plugin));
}

}  // namespace mbobs::detail
