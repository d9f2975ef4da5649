#pragma once
/// errorEKF's "heading_velocity" option: the velocity errors of two DOFs (a vehicle's x, y) are
/// taken in a frame that turns with an angle DOF (its yaw). A correction δψ of the angle then
/// also turns the velocity (ẋ, ẏ) by δψ instead of leaving it fixed in the global frame, so
///  - a heading error is seen by readings of the velocity's direction (a GPS velocity and
///    course): h's column of δψ gains ∂h/∂(ẋ, ẏ)·(−ẏ, ẋ);
///  - the position error grows with it: δx' = δẋ − ẏ δψ, δy' = δẏ + ẋ δψ in the prediction;
///  - the correction keeps the sideslip (the angle between heading and velocity) that the
///    dynamics produced, instead of creating one the tyres then fight.
/// "heading_velocity": null is the same as leaving the key out (off), so a tuning override can
/// switch it off.
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "mbobs/model.hpp"
#include "mbobs/state.hpp"

namespace mbobs::filters {

class HeadingVelocity {
public:
  /// Reads {"angle": DOF, "velocity": [DOF, DOF]}
  /// at `location`; every DOF must be estimated (`estimated`: positions in independentIndices()).
  /// Throws InputError naming location and field.
  void read(const nlohmann::json& value, const std::string& location, const Model& model,
            const std::vector<int>& estimated);
  bool active() const { return angle_ >= 0; }
  nlohmann::json resolved() const { return resolved_; }
  /// P ← T P Tᵀ, T = I + Δt E (E: −ẏ, ẋ in the angle's column of the rows of x, y); after
  /// P = F P Fᵀ + Qd. O(state size).
  void predict(Eigen::MatrixXd& P, const State& state, const std::vector<int>& independent, double dt) const;
  /// Adds the velocity's dependence on δψ to H (p × 2f, [∂/∂z, ∂/∂ż] of every DOF).
  void addToJacobian(Eigen::MatrixXd& H, int f, const State& state, const std::vector<int>& independent) const;
  /// Turns the DOF velocities zp (size f) by the correction δψ of dxFull (size 2f).
  void turnVelocity(const Eigen::VectorXd& dxFull, Eigen::VectorXd& zp) const;

private:
  int angle_ = -1, vx_ = -1, vy_ = -1;     // positions in independentIndices()
  int sAngle_ = -1, sVx_ = -1, sVy_ = -1;  // positions in the error state's DOF block
  nlohmann::json resolved_;
};

}  // namespace mbobs::filters
