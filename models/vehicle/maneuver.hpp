#pragma once
/// The measured inputs of a vehicle run as time series: steering angle, drive torque and brake
/// pressure, read from a CSV file with exactly this header line
///
///   t_s,steering_rad,drive_torque_Nm,brake_pressure_Pa
///
/// and one row of four finite numbers per instant, times strictly increasing, brake pressure
/// ≥ 0 (blank lines are allowed only at the end). The columns may come in any order among
/// others, which are not read and may be empty: a recorded log (docs/vehicle-log-format.md,
/// written by `mbobs record-log` with the inputs at every step) is a maneuver file too. Between rows the inputs are interpolated
/// linearly; before the first and after the last row they hold the end values. The steering
/// column is whatever the model's "steering_ratio" makes of it (road-wheel angle for ratio 1).
/// Errors name the file and line ("slalom.csv:17: expected 4 numbers, got 3").
///
/// Immutable once read; queries are const, allocation-free and thread-safe.
#include <filesystem>
#include <string>
#include <vector>

#include "mbobs/csv_table.hpp"

namespace mbobs::vehicle {

/// The inputs at one instant. Rates are the slopes of the linear interpolation (the right-hand
/// slope at a row's time; 0 outside the table).
struct ManeuverInputs {
  double steering = 0.0;       ///< rad
  double steeringRate = 0.0;   ///< rad/s
  double driveTorque = 0.0;    ///< N·m
  double brakePressure = 0.0;  ///< Pa
};

class Maneuver {
public:
  /// No inputs: everything 0 at every time.
  Maneuver() = default;
  /// Reads the file line by line within `limits` (the CSV reader's: line length, cells of the
  /// header, rows, rows × cells); throws InputError with file:line.
  static Maneuver fromFile(const std::filesystem::path& file, const CsvLimits& limits = {});
  /// Parses CSV text; `name` stands for the file in messages.
  static Maneuver fromText(const std::string& text, const std::string& name, const CsvLimits& limits = {});

  /// The input columns after t_s, in the order of ManeuverInputs (steering, torque, pressure):
  /// the names a recorded log carries them under (Model::inputNames).
  static const std::vector<std::string>& inputColumns();

  ManeuverInputs at(double t) const;
  bool empty() const { return t_.empty(); }
  double startTime() const { return t_.empty() ? 0.0 : t_.front(); }
  double endTime() const { return t_.empty() ? 0.0 : t_.back(); }
  std::size_t size() const { return t_.size(); }
  const std::string& source() const { return source_; }

private:
  static Maneuver fromLines(CsvLines& lines);
  static Maneuver readLines(CsvLines& lines);
  std::vector<double> t_, steering_, torque_, pressure_;
  std::string source_;
};

}  // namespace mbobs::vehicle
