#include "error_ekf_options.hpp"

#include <algorithm>

#include "choice.hpp"
#include "dof_names.hpp"
#include "error_ekf_parameters.hpp"
#include "mbobs/json_reader.hpp"

namespace mbobs::filters {
namespace {
using Options = ErrorEkfOptions;
const Names<Options::Formulation> kFormulations{{"ali3p", Options::Formulation::ali3p},
                                                {"matrixr", Options::Formulation::matrixr}};
const Names<Options::Correction> kCorrections{{"first_order", Options::Correction::firstOrder},
                                              {"projected", Options::Correction::projected},
                                              {"position_problem", Options::Correction::positionProblem}};
const Names<Options::Linearisation> kLinearisations{{"kinematic", Options::Linearisation::kinematic},
                                                    {"dynamic", Options::Linearisation::dynamic}};
const Names<Options::Transition> kTransitions{{"kinematic", Options::Transition::kinematic},
                                              {"dynamic", Options::Transition::dynamic},
                                              {"exact", Options::Transition::exact}};
const Names<Ali3pOptions::SparseTangent> kSparseTangents{{"auto", Ali3pOptions::SparseTangent::automatic},
                                                         {"cholesky", Ali3pOptions::SparseTangent::cholesky},
                                                         {"lu", Ali3pOptions::SparseTangent::lu}};
const Names<bool> kUpdates{{"batch", false}, {"sequential", true}};
const Names<bool> kStarts{{"zero", false}, {"given", true}};

// The position in model.independentIndices() of the DOF `name`, entry i of `key`.
int dofAt(const JsonReader& reader, const Model& model, const std::string& key, std::size_t i, const std::string& name) {
  return dofPosition(model, name, reader.locationOf(key) + "/" + std::to_string(i));
}

// The raw strings, until the reader's finish() has refused unknown keys.
struct Given {
  std::string formulation, correction, linearSolver, sparseTangent, update, start, accelerationJacobian, transition;
  bool penalty = false, sensitivityRefresh = false, linearisationRefresh = false, sparseTangentKey = false;
  nlohmann::json heading;
};

Given readKeys(JsonReader& reader, Options& o, const NoiseParameters& noiseDefaults) {
  Given g;
  o.noise = NoiseParameters::read(reader, noiseDefaults, NoiseParameters::dofStateKeys());
  g.formulation = reader.string("formulation", "ali3p");
  g.penalty = reader.has("penalty");
  o.penalty = reader.positiveNumber("penalty", o.penalty);
  g.correction = reader.string("correction", "first_order");
  g.linearSolver = reader.string("linear_solver", "auto");
  g.sparseTangent = reader.string("sparse_tangent", "auto");
  g.update = reader.string("update", "batch");
  g.start = reader.string("start_acceleration", "zero");
  g.accelerationJacobian = reader.string("acceleration_jacobian", "kinematic");
  g.transition = reader.string("transition", "kinematic");
  g.sensitivityRefresh = reader.has("sensitivity_refresh_steps");
  o.sensitivityRefresh = reader.integer("sensitivity_refresh_steps", 1);
  g.linearisationRefresh = reader.has("linearisation_refresh_steps");
  o.linearisationRefresh = reader.integer("linearisation_refresh_steps", 1);
  o.quasiStaticNames = dofNameList(reader, "quasi_static_dofs");
  o.excludedNames = dofNameList(reader, "excluded_dofs");
  o.kinematicNames = dofNameList(reader, "acceleration_kinematic_dofs");
  g.heading = reader.has("heading_velocity") ? reader.value("heading_velocity") : nlohmann::json();
  g.sparseTangentKey = reader.has("sparse_tangent");
  reader.finish();
  return g;
}

// The choices and the ranges, in the order the messages have always come.
void checkKeys(const JsonReader& reader, Options& o, const Given& g) {
  o.startFromGivenAcceleration = chosen(reader, "start_acceleration", g.start, kStarts);
  o.accelerationJacobian = chosen(reader, "acceleration_jacobian", g.accelerationJacobian, kLinearisations);
  o.transition = chosen(reader, "transition", g.transition, kTransitions);
  if (g.sensitivityRefresh && o.transition != Options::Transition::dynamic && o.quasiStaticNames.empty())
    throw InputError(reader.locationOf("sensitivity_refresh_steps") +
                     ": expected no sensitivity_refresh_steps without \"transition\": \"dynamic\" or "
                     "quasi_static_dofs (it paces their linearisation), got one");
  if (o.sensitivityRefresh < 1)
    throw InputError(reader.locationOf("sensitivity_refresh_steps") + ": expected an integer ≥ 1, got " +
                     std::to_string(o.sensitivityRefresh));
  if (o.linearisationRefresh < 1)
    throw InputError(reader.locationOf("linearisation_refresh_steps") + ": expected an integer ≥ 1, got " +
                     std::to_string(o.linearisationRefresh));
  o.sequentialUpdate = chosen(reader, "update", g.update, kUpdates);
  try {
    o.linearSolver = parseLinearSolverChoice(g.linearSolver);
  } catch (const InputError& e) {
    throw InputError(reader.locationOf("linear_solver") + ": " + e.what());
  }
  o.sparseTangent = chosen(reader, "sparse_tangent", g.sparseTangent, kSparseTangents);
  o.formulation = chosen(reader, "formulation", g.formulation, kFormulations);
  if (g.sparseTangentKey && o.formulation != Options::Formulation::ali3p)
    throw InputError(reader.locationOf("sparse_tangent") + ": expected no sparse_tangent with \"formulation\": \"" +
                     g.formulation + "\" (it is ALI3-P's tangent matrix), got one");
  if (g.penalty && o.formulation != Options::Formulation::ali3p)
    throw InputError(reader.locationOf("penalty") + ": expected no penalty with \"formulation\": \"" + g.formulation +
                     "\" (the penalty α is ALI3-P's), got one");
  o.correction = chosen(reader, "correction", g.correction, kCorrections);
  if (g.linearisationRefresh && o.linearisationRefresh > 1 && o.correction != Options::Correction::positionProblem)
    throw InputError(reader.locationOf("linearisation_refresh_steps") + ": expected 1 with \"correction\": \"" +
                     g.correction +
                     "\" (it corrects through R at every step with readings, so the linearisation is "
                     "fresh anyway), got " + std::to_string(o.linearisationRefresh));
}

// The DOF names on the model: which errors are estimated, heading_velocity, the
// acceleration-kinematic and quasi-static DOFs.
void resolveDofs(const JsonReader& reader, Options& o, const Model& model, const nlohmann::json& heading) {
  const int f = model.dofCount();
  // A DOF no sensor observes makes its error variance grow without bound; excluded, it just
  // follows the dynamics.
  o.estimated = estimatedDofs(reader.locationOf("excluded_dofs"), model, o.excludedNames);
  for (int j = 0; j < f; ++j)
    if (std::find(o.estimated.begin(), o.estimated.end(), j) == o.estimated.end()) o.excluded.push_back(j);
  if (!heading.is_null()) {
    // The projected correction updates q̇ to first order at the predicted state and does not
    // pass through the independent velocities that heading_velocity turns.
    if (o.correction == Options::Correction::projected)
      throw InputError(reader.locationOf("heading_velocity") +
                       ": expected no heading_velocity with \"correction\": \"projected\" (not "
                       "supported together), got both");
    o.heading.read(heading, reader.locationOf("heading_velocity"), model, o.estimated);
  }
  for (std::size_t i = 0; i < o.kinematicNames.size(); ++i)
    o.kinematicOnly.push_back(dofAt(reader, model, "acceleration_kinematic_dofs", i, o.kinematicNames[i]));
  for (std::size_t i = 0; i < o.quasiStaticNames.size(); ++i) {
    const int dof = dofAt(reader, model, "quasi_static_dofs", i, o.quasiStaticNames[i]);
    const auto at = std::find(o.estimated.begin(), o.estimated.end(), dof);
    if (at == o.estimated.end())
      throw InputError(reader.locationOf("quasi_static_dofs") + "/" + std::to_string(i) +
                       ": expected an estimated DOF (not in excluded_dofs), got '" + o.quasiStaticNames[i] + "'");
    o.quasiStaticColumns.push_back(static_cast<int>(at - o.estimated.begin()));
  }
  // The full Jacobian ∂z̈/∂(z, ż) couples every DOF; its rows for excluded DOFs would be dropped.
  if (o.transition == Options::Transition::exact && !o.excluded.empty())
    throw InputError(reader.locationOf("excluded_dofs") +
                     ": expected none with \"transition\": \"exact\" (its full Jacobian couples every DOF), got " +
                     std::to_string(o.excluded.size()));
  if (!o.quasiStaticColumns.empty() && o.excluded.empty())
    throw InputError(reader.locationOf("quasi_static_dofs") +
                     ": expected excluded_dofs to move (the quasi-static response is that of the excluded DOFs), got none");
}
}  // namespace

ErrorEkfOptions ErrorEkfOptions::read(const nlohmann::json& parameters, const std::string& location,
                                      const Model& model, const NoiseParameters& noiseDefaults) {
  ErrorEkfOptions o;
  JsonReader reader(parameters, location);
  reader.declare(kErrorEkfParameters);
  const Given given = readKeys(reader, o, noiseDefaults);
  checkKeys(reader, o, given);
  resolveDofs(reader, o, model, given.heading);
  return o;
}

nlohmann::json ErrorEkfOptions::resolved() const {
  nlohmann::json out = nlohmann::json::object();
  noise.writeTo(out);
  const bool ali3p = formulation == Formulation::ali3p;
  out["formulation"] = nameOf(formulation, kFormulations);
  if (ali3p) out["penalty"] = penalty;
  out["correction"] = nameOf(correction, kCorrections);
  out["linear_solver"] = linearSolverChoiceName(linearSolver);
  if (ali3p) out["sparse_tangent"] = nameOf(sparseTangent, kSparseTangents);
  out["update"] = nameOf(sequentialUpdate, kUpdates);
  out["start_acceleration"] = nameOf(startFromGivenAcceleration, kStarts);
  out["acceleration_jacobian"] = nameOf(accelerationJacobian, kLinearisations);
  out["excluded_dofs"] = excludedNames;
  out["transition"] = nameOf(transition, kTransitions);
  out["quasi_static_dofs"] = quasiStaticNames;
  if (transition == Transition::dynamic || !quasiStaticNames.empty())
    out["sensitivity_refresh_steps"] = sensitivityRefresh;
  out["linearisation_refresh_steps"] = linearisationRefresh;
  if (heading.active()) out["heading_velocity"] = heading.resolved();
  out["acceleration_kinematic_dofs"] = kinematicNames;
  return out;
}

}  // namespace mbobs::filters
