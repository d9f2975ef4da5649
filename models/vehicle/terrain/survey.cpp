#include "survey.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "mbobs/error.hpp"
#include "mbobs/text.hpp"

namespace mbobs::vehicle {

namespace {

constexpr std::array<const char*, 3> kColumns{"x_m", "y_m", "z_m"};

std::string trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string::npos) return "";
  const auto last = s.find_last_not_of(" \t");
  return s.substr(first, last - first + 1);
}

std::vector<std::string> splitCells(const std::string& line) {
  std::vector<std::string> cells;
  std::size_t start = 0;
  while (true) {
    const auto comma = line.find(',', start);
    cells.push_back(trim(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return cells;
}

// The whole cell must be a number (std::from_chars: locale-independent, no partial reads).
// Returns "" or what was expected and found ("expected a number, got \"zero\"").
std::string parseNumber(const std::string& cell, double& value) {
  const char* first = cell.data();
  const char* last = cell.data() + cell.size();
  if (first != last && *first == '+') ++first;  // from_chars refuses a leading '+'
  if (first == last) return "expected a number (a coordinate in m), got an empty cell";
  const auto result = std::from_chars(first, last, value);
  const std::string shown = quoteBytes(cell, 40);
  if (result.ec == std::errc::result_out_of_range)
    return "expected a finite number, got " + shown + " (out of the range of a double)";
  if (result.ec != std::errc() || result.ptr != last) return "expected a number (a coordinate in m), got " + shown;
  if (!std::isfinite(value)) return "expected a finite number, got " + shown + " (NaN and Inf are not coordinates)";
  return "";
}

}  // namespace

Survey readSurvey(const std::filesystem::path& file) {
  Survey survey;
  survey.source = file.string();
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(survey.source + ": cannot open the survey file");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw InputError(survey.source + ": cannot read the survey file");
  std::string text = buffer.str();
  if (text.rfind("\xEF\xBB\xBF", 0) == 0) text.erase(0, 3);

  const std::string& src = survey.source;
  auto at = [&src](int line) { return src + ":" + std::to_string(line) + ": "; };

  std::array<int, 3> columnOf{-1, -1, -1};  // position of x_m, y_m, z_m in a row
  std::size_t cellCount = 0;
  bool haveHeader = false;
  int lineNumber = 0;
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    ++lineNumber;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::string content = trim(line);
    if (content.empty() || content[0] == '#') continue;
    const std::vector<std::string> cells = splitCells(line);
    if (!haveHeader) {
      haveHeader = true;
      cellCount = cells.size();
      for (std::size_t c = 0; c < cells.size(); ++c) {
        int known = -1;
        for (std::size_t k = 0; k < kColumns.size(); ++k)
          if (cells[c] == kColumns[k]) known = static_cast<int>(k);
        if (known < 0)
          throw InputError(at(lineNumber) + "unknown column " + quoteBytes(cells[c], 40) +
                           " in the header; expected the columns x_m,y_m,z_m");
        if (columnOf[static_cast<std::size_t>(known)] >= 0)
          throw InputError(at(lineNumber) + "column '" + cells[c] + "' appears twice in the header");
        columnOf[static_cast<std::size_t>(known)] = static_cast<int>(c);
      }
      for (std::size_t k = 0; k < kColumns.size(); ++k)
        if (columnOf[k] < 0)
          throw InputError(at(lineNumber) + "missing column '" + kColumns[k] +
                           "' in the header; expected the columns x_m,y_m,z_m");
      continue;
    }
    if (cells.size() != cellCount)
      throw InputError(at(lineNumber) + "expected " + std::to_string(cellCount) + " cells, got " +
                       std::to_string(cells.size()));
    std::array<double, 3> xyz{};
    for (std::size_t k = 0; k < kColumns.size(); ++k) {
      const std::string& cell = cells[static_cast<std::size_t>(columnOf[k])];
      const std::string refused = parseNumber(cell, xyz[k]);
      if (!refused.empty())
        throw InputError(at(lineNumber) + "column " + kColumns[k] + ": " + refused);
    }
    survey.points.push_back({xyz[0], xyz[1], xyz[2], lineNumber});
  }
  survey.lastLine = lineNumber;
  if (!haveHeader) throw InputError(src + ":1: empty survey file; expected the header x_m,y_m,z_m");
  return survey;
}

}  // namespace mbobs::vehicle
