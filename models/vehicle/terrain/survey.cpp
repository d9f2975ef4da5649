#include "survey.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <memory>
#include <new>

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

// The survey's lines from `lines` into `survey` (survey.source already set).
void readSurveyLines(CsvLines& lines, Survey& survey) {
  const std::string& src = survey.source;
  auto at = [&src](std::size_t line) { return src + ":" + std::to_string(line) + ": "; };

  std::array<int, 3> columnOf{-1, -1, -1};  // position of x_m, y_m, z_m in a row
  std::size_t cellCount = 0;
  bool haveHeader = false;
  std::string_view text;
  while (lines.next(text)) {
    const std::size_t lineNumber = lines.lineNumber();
    std::string line(text);
    if (lineNumber == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::string content = trim(line);
    if (content.empty() || content[0] == '#') continue;
    if (!haveHeader) lines.checkColumns(line);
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
    lines.checkRow(survey.points.size(), cellCount);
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
    survey.points.push_back({xyz[0], xyz[1], xyz[2], static_cast<int>(lineNumber)});
  }
  survey.lastLine = static_cast<int>(lines.lineNumber());
  if (!haveHeader) throw InputError(src + ":1: empty survey file; expected the header x_m,y_m,z_m");
}

}  // namespace

Survey readSurvey(const std::filesystem::path& file, const CsvLimits& limits) {
  Survey survey;
  survey.source = file.string();
  const std::unique_ptr<CsvLines> lines = CsvLines::open(file, limits, "cannot open the survey file");
  try {
    readSurveyLines(*lines, survey);
  } catch (const std::bad_alloc&) {
    throw InputError(survey.source + ": out of memory while reading the survey (lower the size of the file)");
  }
  return survey;
}

}  // namespace mbobs::vehicle
