#include "single_track_parameters.hpp"

#include "mbobs/error.hpp"
#include "mbobs/json_reader.hpp"
#include "single_track_parameter_declarations.hpp"

namespace mbobs::single_track {

const std::vector<std::string>& SingleTrackParameters::inputNames() {
  static const std::vector<std::string> names = {"steering_rad", "longitudinal_acceleration_m_s2"};
  return names;
}

SingleTrackParameters SingleTrackParameters::fromJson(const nlohmann::json& j, const std::string& location) {
  JsonReader r(j, location);
  r.declare(kSingleTrackParameters);
  SingleTrackParameters p;
  p.mass = r.positiveNumber("mass_kg", p.mass);
  p.yawInertia = r.positiveNumber("yaw_inertia_kg_m2", p.yawInertia);
  p.cgToFrontAxle = r.positiveNumber("cg_to_front_axle_m", p.cgToFrontAxle);
  p.cgToRearAxle = r.positiveNumber("cg_to_rear_axle_m", p.cgToRearAxle);
  p.frontCorneringStiffness = r.positiveNumber("front_cornering_stiffness_N_rad", p.frontCorneringStiffness);
  p.rearCorneringStiffness = r.positiveNumber("rear_cornering_stiffness_N_rad", p.rearCorneringStiffness);
  p.slipLowSpeed = r.positiveNumber("slip_low_speed_m_s", p.slipLowSpeed);
  p.cgHeight = r.number("cg_height_m", p.cgHeight);
  p.initialSpeed = r.number("initial_speed_m_s", p.initialSpeed);
  p.initialYawRate = r.number("initial_yaw_rate_rad_s", p.initialYawRate);
  const auto position = r.numbers("initial_position_m", {p.initialPosition[0], p.initialPosition[1]}, 2);
  p.initialPosition = {position[0], position[1]};
  p.initialYaw = r.number("initial_yaw_rad", p.initialYaw);
  if (r.has("maneuver"))
    p.maneuver = TimeSeriesSource::fromJson(r.value("maneuver"), r.locationOf("maneuver"), inputNames());
  p.baseDirectory = r.string("base_directory", p.baseDirectory);
  r.finish();
  return p;
}

nlohmann::json SingleTrackParameters::toJson() const {
  nlohmann::json j = {
      {"mass_kg", mass},
      {"yaw_inertia_kg_m2", yawInertia},
      {"cg_to_front_axle_m", cgToFrontAxle},
      {"cg_to_rear_axle_m", cgToRearAxle},
      {"front_cornering_stiffness_N_rad", frontCorneringStiffness},
      {"rear_cornering_stiffness_N_rad", rearCorneringStiffness},
      {"slip_low_speed_m_s", slipLowSpeed},
      {"cg_height_m", cgHeight},
      {"initial_speed_m_s", initialSpeed},
      {"initial_yaw_rate_rad_s", initialYawRate},
      {"initial_position_m", initialPosition},
      {"initial_yaw_rad", initialYaw},
  };
  if (!maneuver.file.empty()) j["maneuver"] = maneuver.toJson();
  if (!baseDirectory.empty()) j["base_directory"] = baseDirectory;
  return j;
}

}  // namespace mbobs::single_track
