#pragma once
/// The abstract multibody model: natural (dependent) coordinates q of size n, m holonomic,
/// scleronomic constraints Φ(q) = 0, and f = n − m independent coordinates z ⊂ q. A model
/// with redundant constraints (a double parallelogram's third rod) has m > n − f: Φq is then of
/// rank n − f < m, and the kinematics solve it by least squares (kinematics.hpp).
///
/// A Model is immutable once built: every evaluation is const and writes into caller-owned
/// storage sized (n), (m), (m×n) or (n×n), so estimators can keep per-run workspaces and
/// allocate nothing per step (the Pinocchio Model/Data split; workspaces live in Kinematics
/// and the dynamics objects). Units are SI: metres for point coordinates, radians for angles.
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json_fwd.hpp>

#include "mbobs/error.hpp"
#include "mbobs/model_errors.hpp"

namespace mbobs {

using VectorRef = Eigen::Ref<Eigen::VectorXd>;
using MatrixRef = Eigen::Ref<Eigen::MatrixXd>;
using ConstVectorRef = const Eigen::Ref<const Eigen::VectorXd>&;
using ConstMatrixRef = const Eigen::Ref<const Eigen::MatrixXd>&;

/// A point of a planar model: either fixed to the ground (position in metres) or given by
/// the entries xIndex, yIndex of q (0-based).
struct PlanarPoint {
  bool fixed = false;
  int xIndex = -1;
  int yIndex = -1;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
};

/// A rigid body of a planar model seen through two of its points (first → second defines its
/// direction). angleIndex is the coordinate that holds its absolute angle, or −1.
struct PlanarBody {
  std::string name;
  PlanarPoint first;
  PlanarPoint second;
  int angleIndex = -1;
};

/// A rigid body of a spatial model in natural coordinates: a basic point r and three orthonormal
/// unit vectors u, v, w fixed to the body (its x, y, z axes), each stored in q as three
/// consecutive entries (x, y, z in the global frame) starting at the given 0-based index. A point
/// with body coordinates (a, b, c) is at r + a·u + b·v + c·w; the angular velocity in body axes is
/// (v̇·w, ẇ·u, u̇·v).
struct SpatialBody {
  std::string name;
  int pointIndex = -1;
  int xAxisIndex = -1;
  int yAxisIndex = -1;
  int zAxisIndex = -1;
};

/// The entries of an r×c matrix that may be non-zero, as (row[k], col[k]) pairs (0-based, no
/// pair twice). A sparse evaluation fills one value per entry, in this order.
struct MBOBS_VISIBLE SparsityPattern {
  int rows = 0;
  int cols = 0;
  std::vector<int> row, col;

  std::size_t size() const { return row.size(); }
  void add(int r, int c) {
    row.push_back(r);
    col.push_back(c);
  }
  /// Every entry, column by column.
  static SparsityPattern dense(int rows, int cols);
};

class MBOBS_VISIBLE Model {
public:
  virtual ~Model();

  virtual std::string name() const = 0;
  virtual int coordinateCount() const = 0;  ///< n
  virtual int constraintCount() const = 0;  ///< m
  /// Indices in q of the independent coordinates z (0-based, size f, fixed for the model).
  virtual const std::vector<int>& independentIndices() const = 0;
  /// Indices in q of the other coordinates, ascending (size n − f).
  const std::vector<int>& dependentIndices() const;
  int dofCount() const { return static_cast<int>(independentIndices().size()); }
  /// One short name per coordinate, in order ("x1", "theta", ...).
  virtual std::vector<std::string> coordinateNames() const = 0;

  /// Approximate initial q: its independent entries are the initial DOF values, the rest
  /// only a starting guess for the position problem.
  virtual Eigen::VectorXd initialPositionGuess() const = 0;
  /// Initial independent velocities (f).
  virtual Eigen::VectorXd initialIndependentVelocity() const = 0;

  /// Whether massMatrix ignores q (true for the linkages); formulations may then cache it.
  virtual bool hasConstantMassMatrix() const { return true; }
  /// Mass matrix M(q) (n×n, symmetric, may be singular in coordinates without inertia).
  virtual void massMatrix(ConstVectorRef q, MatrixRef M) const = 0;

  /// Φ(q) (m).
  virtual void constraints(ConstVectorRef q, VectorRef phi) const = 0;
  /// Φq = ∂Φ/∂q (m×n).
  virtual void constraintJacobian(ConstVectorRef q, MatrixRef phiq) const = 0;
  /// Φ̇q(q, v) = Σ_k (∂Φq/∂q_k)·v_k (m×n), linear in v. With v = q̇ it is dΦq/dt; because every
  /// constraint is a scalar function of q, (∂Φq/∂q_k)·v is also column k of Φ̇q(q, v).
  virtual void constraintJacobianDot(ConstVectorRef q, ConstVectorRef v, MatrixRef out) const = 0;
  /// Φ̇q·q̇ (m), the velocity term of the acceleration constraints.
  virtual void constraintJacobianDotTimesVelocity(ConstVectorRef q, ConstVectorRef qp,
                                                  VectorRef out) const = 0;
  /// ∂(Φ̇q·q̇)/∂q with q̇ held fixed (m×n).
  virtual void velocityTermJacobian(ConstVectorRef q, ConstVectorRef qp, MatrixRef out) const = 0;
  /// ∂(Φq·q̇)/∂q (m×n), used by filters that treat the velocity constraints as measurements.
  /// Mathematically equal to Φ̇q(q, q̇); a model may override it to reproduce a reference bug.
  virtual void constraintVelocityJacobian(ConstVectorRef q, ConstVectorRef qp,
                                          MatrixRef out) const {
    constraintJacobianDot(q, qp, out);
  }

  /// Driving (rheonomic) constraints, for measured inputs such as a steering angle: the
  /// constraints are Φ(q) − b(t) = 0 with b(t) zero except in the driven rows, so Φq does not
  /// depend on t and Φt = −ḃ, Φtt = −b̈. Models without inputs keep the default (b ≡ 0).
  virtual bool hasDrivingConstraints() const { return false; }
  /// b(t), ḃ(t), b̈(t) (m each; units of the driven constraints and their rates).
  virtual void drivingTerms(double t, VectorRef b, VectorRef bDot, VectorRef bDdot) const;

  /// The measured inputs of a run (a vehicle's steering angle, drive torque and brake pressure),
  /// as `mbobs record-log` writes them into a log: one name per input, the SI unit as a suffix,
  /// the names the model reads them back by ("steering_rad", "drive_torque_Nm"). Default: none.
  virtual std::vector<std::string> inputNames() const { return {}; }
  /// The values of inputNames() at time t (s) (size inputNames().size()): the inputs as given,
  /// before any error the model applies to them (a torque-sensor bias of a "true" vehicle).
  virtual void inputs(double t, VectorRef values) const;

  /// Generalized forces Q(q, q̇, t) (n), gravity, springs, dampers and applied torques.
  virtual void forces(ConstVectorRef q, ConstVectorRef qp, double t, VectorRef Q) const = 0;
  /// K = −∂Q/∂q and C = −∂Q/∂q̇ (n×n each).
  virtual void forceJacobians(ConstVectorRef q, ConstVectorRef qp, double t, MatrixRef K,
                              MatrixRef C) const = 0;
  /// Whether K and C are symmetric at every state (gravity, springs and dampers between
  /// coordinates, no velocity-dependent or follower forces such as tyres). The sparse ALI3-P
  /// then factorizes its tangent matrix by Cholesky instead of LU. Default false: LU is right
  /// for any model; a wrong true costs Newton iterations, not accuracy.
  virtual bool hasSymmetricForceJacobians() const { return false; }
  /// Potential energy V(q) (J) of the conservative forces in Q.
  virtual double potentialEnergy(ConstVectorRef q) const = 0;
  /// Kinetic energy ½ q̇ᵀ M q̇ (J). Allocates: not for hot paths.
  double kineticEnergy(ConstVectorRef q, ConstVectorRef qp) const;

  /// Named bodies a sensor can be attached to (planar models).
  virtual std::vector<PlanarBody> planarBodies() const { return {}; }
  /// The body called `name`; throws InputError listing the names available.
  PlanarBody planarBody(const std::string& name) const;
  /// Named bodies a sensor can be attached to (spatial models).
  virtual std::vector<SpatialBody> spatialBodies() const { return {}; }
  /// The spatial body called `name`; throws InputError listing the names available.
  SpatialBody spatialBody(const std::string& name) const;
  /// The index in q of the coordinate called `name` (coordinateNames()); throws InputError
  /// listing the names available.
  int coordinateIndex(const std::string& name) const;

  /// Derived quantities for reports and scoring that no coordinate holds directly (a vehicle's
  /// sideslip angle, tyre loads, ...): one name per value, the SI unit as a suffix
  /// ("sideslip_rad", "tyre_load_fl_N"). Default: none.
  virtual std::vector<std::string> outputNames() const { return {}; }
  /// The values of outputNames() at (q, q̇, q̈, t) (size outputNames().size()).
  virtual void outputs(ConstVectorRef q, ConstVectorRef qp, ConstVectorRef qpp, double t,
                       VectorRef values) const;

  /// The physical parameters, by name with SI units in the key (e.g. "gravity_m_s2").
  virtual nlohmann::json parameters() const = 0;
  /// A modified copy with the given errors applied (the filter's "bad model", the toolbox's
  /// mbeModelErrorDef). Throws InputError for an error kind the model does not have.
  virtual std::unique_ptr<Model> withErrors(const ModelErrors& errors) const = 0;

  // --- Optional sparse structure (large models; see docs/engine.md, "Sparse path") ----------
  // A formulation on the sparse path assembles Φq, Φ̇q(q, v), M, K and C on fixed patterns.
  // Nothing here is required: the patterns default to every entry and the values to the dense
  // methods above, so every model works on the sparse path unchanged (at dense cost). A large
  // model overrides all of them and returns true from hasSparseStructure().

  /// Whether the model overrides the pattern and value methods below. Formulations and
  /// kinematics that see false evaluate the dense methods (into their own workspaces, so that
  /// still allocates nothing per step) and pick the pattern entries from them.
  virtual bool hasSparseStructure() const { return false; }
  /// Entries of Φq (m×n) that may be non-zero at some q, every branch of a switching
  /// constraint included. Φ̇q(q, v) and ∂(Φ̇q q̇)/∂q have their non-zeros within the same
  /// pattern (any derivative of constraint i lives in the columns it depends on); the sparse
  /// kinematic derivatives read them there only. Default: dense.
  virtual SparsityPattern constraintJacobianPattern() const;
  /// Entries of M(q) (n×n), listed in both triangles. Default: dense.
  virtual SparsityPattern massMatrixPattern() const;
  /// Entries of K and C (n×n, one pattern for both), listed in both triangles. Default: dense.
  virtual SparsityPattern forceJacobianPattern() const;
  /// Φq(q) on constraintJacobianPattern(), one value per entry in pattern order.
  /// The defaults of these four value methods evaluate the dense method into a temporary
  /// (allocating); a model with hasSparseStructure() overrides them without allocation.
  virtual void constraintJacobianValues(ConstVectorRef q, VectorRef values) const;
  /// Φ̇q(q, v) on constraintJacobianPattern().
  virtual void constraintJacobianDotValues(ConstVectorRef q, ConstVectorRef v,
                                           VectorRef values) const;
  /// M(q) on massMatrixPattern().
  virtual void massMatrixValues(ConstVectorRef q, VectorRef values) const;
  /// K and C on forceJacobianPattern(), exactly as forceJacobians (not symmetrized: the sparse
  /// ALI3-P takes their symmetric parts itself; errorEKF's dynamic acceleration Jacobian needs
  /// the exact ones).
  virtual void forceJacobianValues(ConstVectorRef q, ConstVectorRef qp, double t, VectorRef kValues,
                                   VectorRef cValues) const;

protected:
  /// Call once the independent indices are known (from the derived constructor).
  void setDependentIndices();

private:
  std::vector<int> dependentIndices_;
};

}  // namespace mbobs
