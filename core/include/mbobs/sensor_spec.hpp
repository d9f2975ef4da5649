#pragma once
/// The compact command-line form of a sensor:
///
///   <plugin>:<attach>[:<key>=<value>{,<key>=<value>}]
///
/// e.g. "gyroscope:coupler" → {plugin "gyroscope", {"attach": "coupler"}} and
/// "accelerometer:crank:position_m=[2,0],axis_angle_rad=1.5707963267948966,sigma=0.05".
/// A value is a JSON array if it starts with '[' (commas inside brackets do not separate
/// parameters), an integer or a finite decimal number if it reads as one entirely, true or
/// false, and otherwise a string. Whitespace around each part is ignored. The parameters
/// themselves are checked by the sensor plugin, not here.
#include <string>

#include <nlohmann/json.hpp>

#include "mbobs/error.hpp"

namespace mbobs {

struct SensorSpec {
  std::string plugin;          ///< the sensor plugin's name ("gyroscope")
  nlohmann::json parameters;   ///< a JSON object, always with "attach"
};

/// Parses one sensor spec; throws InputError quoting `text` if it is malformed: text that is not
/// UTF-8 (the parameters become JSON, which holds only UTF-8), an empty plugin
/// or attachment, an empty item, an item without '=', a key that is empty or holds other
/// characters than letters, digits and '_', a repeated key (or "attach" given again), an
/// unbalanced '[' or invalid array (or one nested deeper than kMaxJsonDepth), or a ':' inside the
/// parameter list.
MBOBS_VISIBLE SensorSpec parseSensorSpec(const std::string& text);

}  // namespace mbobs
