#include "maneuver.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "mbobs/error.hpp"

namespace mbobs::vehicle {
namespace {

constexpr const char* kHeader = "t_s,steering_rad,drive_torque_Nm,brake_pressure_Pa";
// The columns read, in the order of ManeuverInputs' storage; a file may order them freely and
// carry other columns (a recorded log's sensor channels, notes), which are not read.
constexpr const char* kColumns[4] = {"t_s", "steering_rad", "drive_torque_Nm", "brake_pressure_Pa"};

// The cells of one line split at ',' (a trailing ',' gives a last empty cell).
std::vector<std::string> cellsOf(const std::string& content) {
  std::vector<std::string> cells;
  std::stringstream row(content);
  std::string cell;
  while (std::getline(row, cell, ',')) cells.push_back(cell);
  if (!content.empty() && content.back() == ',') cells.emplace_back();
  return cells;
}

std::string trimmed(std::string s) {
  while (!s.empty() && (s.back() == '\r' || s.back() == ' ' || s.back() == '\t')) s.pop_back();
  std::size_t start = 0;
  while (start < s.size() && (s[start] == ' ' || s[start] == '\t')) ++start;
  return s.substr(start);
}

// A strictly parsed finite number (the whole cell, surrounding blanks allowed).
bool parseNumber(const std::string& cell, double& out) {
  const std::string s = trimmed(cell);
  if (s.empty()) return false;
  errno = 0;
  char* end = nullptr;
  out = std::strtod(s.c_str(), &end);
  return errno == 0 && end == s.c_str() + s.size() && std::isfinite(out);
}

}  // namespace

Maneuver Maneuver::fromFile(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string() + ": cannot open the maneuver file");
  std::ostringstream text;
  text << in.rdbuf();
  return fromText(text.str(), file.string());
}

Maneuver Maneuver::fromText(const std::string& text, const std::string& name) {
  Maneuver m;
  m.source_ = name;
  std::istringstream in(text);
  std::string line;
  int number = 0;
  bool header = false;
  std::size_t width = 0;   // cells per row: the header's
  std::size_t column[4];   // the cell index of each of kColumns
  int blankFrom = 0;  // first line of a run of blank lines (0: none pending)
  while (std::getline(in, line)) {
    ++number;
    const std::string content = trimmed(line);
    const std::string where = name + ":" + std::to_string(number) + ": ";
    if (content.empty()) {
      if (blankFrom == 0) blankFrom = number;
      continue;
    }
    if (blankFrom != 0)
      throw InputError(name + ":" + std::to_string(blankFrom) + ": blank line inside the table");
    if (!header) {
      std::vector<std::string> names = cellsOf(content);
      for (auto& n : names) n = trimmed(n);
      std::string missing;
      for (int i = 0; i < 4; ++i) {
        const auto first = std::find(names.begin(), names.end(), kColumns[i]);
        if (first == names.end()) {
          missing += (missing.empty() ? "'" : ", '") + std::string(kColumns[i]) + "'";
          continue;
        }
        if (std::find(first + 1, names.end(), kColumns[i]) != names.end())
          throw InputError(where + "column '" + kColumns[i] + "' appears twice in the header");
        column[i] = static_cast<std::size_t>(first - names.begin());
      }
      if (!missing.empty())
        throw InputError(where + "expected a header with the columns " + std::string(kHeader) +
                         " (any order, other columns allowed); missing " + missing + " in '" + content + "'");
      width = names.size();
      header = true;
      continue;
    }
    const std::vector<std::string> cells = cellsOf(content);
    if (cells.size() != width)
      throw InputError(where + "expected " + std::to_string(width) + " cells as in the header, got " +
                       std::to_string(cells.size()));
    double v[4];
    for (int i = 0; i < 4; ++i)
      if (!parseNumber(cells[column[i]], v[i]))
        throw InputError(where + "column " + kColumns[i] + ": expected a finite number, got '" +
                         trimmed(cells[column[i]]) + "'");
    if (!m.t_.empty() && !(v[0] > m.t_.back()))
      throw InputError(where + "times must increase strictly (" + trimmed(cells[column[0]]) + " after " +
                       std::to_string(m.t_.back()) + ")");
    if (v[3] < 0.0) throw InputError(where + "column brake_pressure_Pa: expected a pressure >= 0");
    m.t_.push_back(v[0]);
    m.steering_.push_back(v[1]);
    m.torque_.push_back(v[2]);
    m.pressure_.push_back(v[3]);
  }
  if (!header) throw InputError(name + ": empty maneuver file (expected the header '" + std::string(kHeader) + "')");
  if (m.t_.empty()) throw InputError(name + ": the maneuver has a header but no rows");
  return m;
}

ManeuverInputs Maneuver::at(double t) const {
  ManeuverInputs out;
  if (t_.empty()) return out;
  if (t <= t_.front() || t_.size() == 1) {
    const bool before = t < t_.front() || t_.size() == 1;
    out = {steering_.front(), 0.0, torque_.front(), pressure_.front()};
    if (!before) out.steeringRate = (steering_[1] - steering_[0]) / (t_[1] - t_[0]);
    return out;
  }
  if (t >= t_.back()) return {steering_.back(), 0.0, torque_.back(), pressure_.back()};
  // Segment [t_k, t_{k+1}) containing t.
  const auto k = static_cast<std::size_t>(std::upper_bound(t_.begin(), t_.end(), t) - t_.begin()) - 1;
  const double h = t_[k + 1] - t_[k];
  const double s = (t - t_[k]) / h;
  out.steering = steering_[k] + s * (steering_[k + 1] - steering_[k]);
  out.steeringRate = (steering_[k + 1] - steering_[k]) / h;
  out.driveTorque = torque_[k] + s * (torque_[k + 1] - torque_[k]);
  out.brakePressure = pressure_[k] + s * (pressure_[k + 1] - pressure_[k]);
  return out;
}

}  // namespace mbobs::vehicle
