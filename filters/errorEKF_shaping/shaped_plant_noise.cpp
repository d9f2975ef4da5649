#include "shaped_plant_noise.hpp"

#include <algorithm>
#include <cmath>

#include <nlohmann/json.hpp>

#include "error_ekf_shaping_parameters.hpp"
#include "choice.hpp"
#include "demo_tuning.hpp"
#include "dof_names.hpp"

namespace mbobs::filters {
namespace {
const Names<bool> kLayouts{{"by_dof", false}, {"reference", true}};

double nonNegative(const nlohmann::json& value, const std::string& location) {
  if (!value.is_number() || !(value.get<double>() >= 0.0) || !std::isfinite(value.get<double>()))
    throw InputError(location + ": expected a non-negative number, got " + value.dump());
  return value.get<double>();
}

// "shaping_noise_zpp": a number for every DOF, or {"<DOF>": value, "default": value}.
void readNoise(JsonReader& reader, const Model& model, ShapingOptions& o) {
  if (!reader.has("shaping_noise_zpp")) return;
  const auto& given = reader.value("shaping_noise_zpp");
  const std::string at = reader.locationOf("shaping_noise_zpp");
  const int f = model.dofCount();
  o.noiseZppGiven.clear();
  if (!given.is_object()) {
    o.noiseZpp = Eigen::VectorXd::Constant(f, nonNegative(given, at));
    o.noiseZppGiven.emplace_back("default", o.noiseZpp[0]);
    return;
  }
  Eigen::VectorXd values = Eigen::VectorXd::Constant(f, given.contains("default") ? nonNegative(given.at("default"), at + "/default") : 1.0);
  for (auto entry = given.begin(); entry != given.end(); ++entry) {
    const double value = nonNegative(entry.value(), at + "/" + entry.key());
    o.noiseZppGiven.emplace_back(entry.key(), value);
    if (entry.key() != "default")
      values[dofPosition(model, entry.key(), at + "/" + entry.key(), "\"default\" for the DOFs not named")] = value;
  }
  o.noiseZpp = values;
}
}  // namespace

ShapingOptions ShapingOptions::read(JsonReader& reader, const Model& model, const ShapingOptions& defaults) {
  ShapingOptions o = defaults;
  readNoise(reader, model, o);
  o.initVarW = reader.nonNegativeNumber("init_var_w", o.initVarW);
  o.window = reader.integer("autocorrelation_window", o.window);
  if (o.window < 3)
    throw InputError(reader.locationOf("autocorrelation_window") + ": expected an integer ≥ 3, got " +
                     std::to_string(o.window));
  const std::string layout = reader.string("noise_state_layout", nameOf(o.referenceLayout, kLayouts));
  o.referenceLayout = chosen(reader, "noise_state_layout", layout, kLayouts);
  return o;
}

ParameterList ShapedPlantNoise::parameters() const { return kErrorEkfShapingParameters; }

void ShapedPlantNoise::read(JsonReader& reader, const Model& model, const std::string& filter) {
  // The demo's σ_zpp per mechanism are tuning data, read and checked as parameters are.
  const auto tuning = DemoTuning::shipped().optionsFor(filter, model.name());
  JsonReader table(tuning.values, tuning.location);
  const auto defaults = ShapingOptions::read(table, model, ShapingOptions{});
  table.finish();
  options_ = ShapingOptions::read(reader, model, defaults);
  if (options_.noiseZpp.size() == 0) options_.noiseZpp = Eigen::VectorXd::Ones(model.dofCount());
}

void ShapedPlantNoise::writeTo(nlohmann::json& out) const {
  nlohmann::json noise = nlohmann::json::object();
  for (const auto& [key, value] : options_.noiseZppGiven) noise[key] = value;
  if (options_.noiseZppGiven.empty()) noise["default"] = 1.0;
  out["shaping_noise_zpp"] = noise;
  out["init_var_w"] = options_.initVarW;
  out["autocorrelation_window"] = options_.window;
  out["noise_state_layout"] = nameOf(options_.referenceLayout, kLayouts);
}

void ShapedPlantNoise::initialize(int dofs, double, Eigen::MatrixXd& P) {
  f_ = dofs;
  const int size = 3 * f_;
  P.bottomRightCorner(size, size).diagonal().setConstant(options_.initVarW);
  Fa_ = Eigen::MatrixXd::Zero(2 * size, 2 * size);
  Fa_.topRightCorner(size, size).setIdentity();
  Qa_ = Eigen::MatrixXd::Zero(2 * size, 2 * size);
  Qa_.diagonal().segment(size + 2 * f_, f_) = options_.noiseZpp;
  weightOf_.resize(static_cast<std::size_t>(size));
  for (int e = 0; e < size; ++e) weightOf_[static_cast<std::size_t>(e)] = options_.referenceLayout ? e / 3 : e % f_;
  w_ = Eigen::VectorXd::Zero(size);
  W1_ = Eigen::VectorXd::Zero(f_);
  samples_ = Eigen::MatrixXd::Zero(f_, options_.window);
  steps_ = 0;
  stored_ = next_ = 0;
}

bool ShapedPlantNoise::predict(const Eigen::MatrixXd& F, Eigen::MatrixXd& P, Eigen::VectorXd& prior,
                               Eigen::MatrixXd& scratch) {
  const int size = 3 * f_;
  Fa_.topLeftCorner(size, size) = F;
  for (int e = 0; e < size; ++e) {
    const double weight = W1_[weightOf_[static_cast<std::size_t>(e)]];
    Fa_(size + e, size + e) = weight;
    prior[e] = w_[e];  // F·0 + I·w
    prior[size + e] = weight * w_[e];
  }
  scratch.noalias() = Fa_ * P;
  P.noalias() = scratch * Fa_.transpose();
  P += Qa_;
  return true;
}

double ShapedPlantNoise::lagOneAutocorrelation(int dof) const {
  // Over the stored samples in time order: Σ (x_k − x̄)(x_{k−1} − x̄) / Σ (x_k − x̄)².
  const int oldest = stored_ < options_.window ? 0 : next_;
  const auto at = [&](int k) { return samples_(dof, (oldest + k) % options_.window); };
  double mean = 0.0;
  for (int k = 0; k < stored_; ++k) mean += at(k);
  mean /= stored_;
  double lagged = 0.0, spread = 0.0;
  for (int k = 0; k < stored_; ++k) {
    const double d = at(k) - mean;
    spread += d * d;
    if (k > 0) lagged += d * (at(k - 1) - mean);
  }
  return spread > 0.0 ? lagged / spread : 0.0;
}

void ShapedPlantNoise::corrected(const Eigen::VectorXd& posterior, const Eigen::MatrixXd&, const Eigen::MatrixXd&,
                                 bool) {
  const int size = 3 * f_;
  w_ = posterior.tail(size);
  ++steps_;
  for (int i = 0; i < f_; ++i) samples_(i, next_) = posterior[2 * f_ + i];
  next_ = (next_ + 1) % options_.window;
  stored_ = std::min(stored_ + 1, options_.window);
  if (steps_ <= 2) return;
  const double divisor = static_cast<double>(std::min<long>(steps_, options_.window));
  for (int i = 0; i < f_; ++i) W1_[i] = std::clamp(W1_[i] + lagOneAutocorrelation(i) / divisor, 0.0, 1.0);
}

}  // namespace mbobs::filters
