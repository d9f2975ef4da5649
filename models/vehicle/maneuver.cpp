#include "maneuver.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <memory>
#include <new>
#include <sstream>
#include <system_error>

#include "mbobs/error.hpp"
#include "mbobs/text.hpp"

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

// A strictly parsed finite number (the whole cell, surrounding blanks allowed; std::from_chars,
// so the locale never changes what a cell means).
bool parseNumber(const std::string& cell, double& out) {
  const std::string s = trimmed(cell);
  const char* first = s.data();
  const char* last = s.data() + s.size();
  if (first != last && *first == '+') ++first;
  if (first == last) return false;
  const auto result = std::from_chars(first, last, out);
  return result.ec == std::errc() && result.ptr == last && std::isfinite(out);
}

/// Shortest text that reads back as the same double.
std::string shortest(double x) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, x);
  return std::string(buffer, result.ptr);
}

}  // namespace

const std::vector<std::string>& Maneuver::inputColumns() {
  static const std::vector<std::string> names(kColumns + 1, kColumns + 4);
  return names;
}

Maneuver Maneuver::fromFile(const std::filesystem::path& file, const CsvLimits& limits) {
  const std::unique_ptr<CsvLines> lines = CsvLines::open(file, limits, "cannot open the maneuver file");
  return fromLines(*lines);
}

Maneuver Maneuver::fromText(const std::string& text, const std::string& name, const CsvLimits& limits) {
  const std::unique_ptr<CsvLines> lines = CsvLines::text(text, name, limits);
  return fromLines(*lines);
}

Maneuver Maneuver::fromLines(CsvLines& lines) {
  try {
    return readLines(lines);
  } catch (const std::bad_alloc&) {
    throw InputError(lines.file() + ": out of memory while reading the maneuver (lower the size of the file)");
  }
}

Maneuver Maneuver::readLines(CsvLines& lines) {
  const std::string& name = lines.file();
  Maneuver m;
  m.source_ = name;
  bool header = false;
  std::size_t width = 0;   // cells per row: the header's
  std::size_t column[4];   // the cell index of each of kColumns
  std::size_t blankFrom = 0;  // first line of a run of blank lines (0: none pending)
  std::size_t lastRowLine = 0;  // line of the last row read, for messages
  std::string_view line;
  while (lines.next(line)) {
    const std::size_t number = lines.lineNumber();
    const std::string content = trimmed(std::string(line));
    const std::string where = name + ":" + std::to_string(number) + ": ";
    if (content.empty()) {
      if (blankFrom == 0) blankFrom = number;
      continue;
    }
    if (blankFrom != 0)
      throw InputError(name + ":" + std::to_string(blankFrom) + ": blank line inside the table");
    if (!header) {
      lines.checkColumns(content);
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
                         " (any order, other columns allowed); missing " + missing + " in " + quoteBytes(content, 80));
      width = names.size();
      header = true;
      continue;
    }
    lines.checkRow(m.t_.size(), width);
    const std::vector<std::string> cells = cellsOf(content);
    if (cells.size() != width)
      throw InputError(where + "expected " + std::to_string(width) + " cells as in the header, got " +
                       std::to_string(cells.size()));
    double v[4];
    for (int i = 0; i < 4; ++i)
      if (!parseNumber(cells[column[i]], v[i]))
        throw InputError(where + "column " + kColumns[i] + ": expected a finite number, got " +
                         quoteBytes(trimmed(cells[column[i]]), 40));
    if (!m.t_.empty() && !(v[0] > m.t_.back()))
      throw InputError(where + "column t_s: expected a time after t = " + shortest(m.t_.back()) + " s (line " +
                       std::to_string(lastRowLine) + "), got " + shortest(v[0]) +
                       (v[0] == m.t_.back() ? " again (a repeated instant)" : " (time goes backwards)"));
    if (v[3] < 0.0)
      throw InputError(where + "column brake_pressure_Pa: expected a pressure >= 0 Pa, got " + shortest(v[3]));
    lastRowLine = number;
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
