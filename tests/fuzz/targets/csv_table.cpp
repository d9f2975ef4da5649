// Fuzz target: the CSV table reader on a log-like schema (time t; a: numbers; b: numbers or
// empty; c: optional), read strictly, with extra columns allowed, and with small limits.
#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include "fuzz_targets.hpp"
#include "mbobs/csv_table.hpp"

namespace mbobs_fuzz {
namespace {

const std::string kCsvFile = "fuzz.csv";

void requireCsv(bool condition, const std::string& what) {
  if (!condition) throw Finding("csv table: " + what);
}

mbobs::CsvSchema schema(bool extraColumns, bool smallLimits) {
  mbobs::CsvSchema s;
  s.require("a", mbobs::CsvCells::numbers, "a reading that is always there");
  s.require("b", mbobs::CsvCells::numbersOrEmpty);
  s.allow("c", mbobs::CsvCells::numbersOrEmpty);
  s.extraColumnsAllowed = extraColumns;
  if (smallLimits) s.limits = {64, 8, 50, 200};
  return s;
}

/// Reads `input`; an accepted table is checked, a refusal's message too.
std::optional<mbobs::CsvTable> read(std::string_view input, const mbobs::CsvSchema& s) {
  try {
    return mbobs::parseCsvTable(input, kCsvFile, s);
  } catch (const mbobs::InputError& e) {
    const std::string message = e.what();
    requireCsv(message.rfind(kCsvFile + ":", 0) == 0, "a refusal that does not start with the file: " + message);
    requireCsv(isOneLine(message), "a refusal of more than one line or with a control byte: " + message);
    requireCsv(message.size() < 4096, "a refusal of " + std::to_string(message.size()) + " bytes");
    return std::nullopt;
  }
}

void check(const mbobs::CsvTable& table, const mbobs::CsvSchema& s) {
  const std::size_t rows = table.rows();
  requireCsv(rows >= 1, "a table without rows");
  requireCsv(table.has("t") && table.has("a") && table.has("b"), "a required column is missing");
  requireCsv(table.columns()[table.timeColumn()] == "t", "the time column is not 't'");
  auto names = table.columns();
  std::sort(names.begin(), names.end());
  requireCsv(std::adjacent_find(names.begin(), names.end()) == names.end(), "a column given twice was accepted");
  if (!s.extraColumnsAllowed)
    for (const auto& name : table.columns()) requireCsv(name == "t" || name == "a" || name == "b" || name == "c", "an unknown column");
  const auto times = table.times();
  for (std::size_t r = 0; r < rows; ++r) {
    requireCsv(std::isfinite(times[r]), "a time that is not finite");
    if (r > 0) requireCsv(times[r] > times[r - 1], "times that do not increase");
    requireCsv(table.rowAtOrBefore(times[r]) == r, "rowAtOrBefore does not find a row's own time");
  }
  for (std::size_t c = 0; c < table.columns().size(); ++c) {
    const auto values = table.values(c);
    const auto mask = table.mask(c);
    requireCsv(values.size() == rows && mask.size() == rows, "a column of another length");
    const bool alwaysThere = c == table.timeColumn() || table.columns()[c] == "a";
    for (std::size_t r = 0; r < rows; ++r) {
      requireCsv(mask[r] == 0 || mask[r] == 1, "a mask that is not 0 or 1");
      if (mask[r] == 1) requireCsv(std::isfinite(values[r]), "a present cell that is not finite");
      else requireCsv(values[r] == 0.0 && !alwaysThere, "an empty cell where the column has none");
    }
  }
  for (std::size_t r = 0; r < rows; ++r) requireCsv(table.values(table.timeColumn())[r] == times[r], "times() differs from t");
  mbobs::requireCoverage(table, times.front(), times.back());  // must not throw
  bool refused = false;
  try {
    mbobs::requireCoverage(table, times.front(), times.back() + 1.0);
  } catch (const mbobs::InputError&) {
    refused = true;
  }
  requireCsv(refused || !(times.back() + 1.0 > times.back()), "a log shorter than the interval was accepted");
}

bool same(const mbobs::CsvTable& x, const mbobs::CsvTable& y) {
  if (x.rows() != y.rows() || x.columns() != y.columns()) return false;
  for (std::size_t c = 0; c < x.columns().size(); ++c)
    if (!std::equal(x.values(c).begin(), x.values(c).end(), y.values(c).begin()) ||
        !std::equal(x.mask(c).begin(), x.mask(c).end(), y.mask(c).begin()))
      return false;
  return true;
}

}  // namespace

Outcome csvTable(std::string_view input) {
  const mbobs::CsvSchema strict = schema(false, false), open = schema(true, false), small = schema(true, true);
  const auto strictTable = read(input, strict);
  const auto openTable = read(input, open);
  const auto smallTable = read(input, small);
  if (strictTable) check(*strictTable, strict);
  if (openTable) check(*openTable, open);
  if (smallTable) check(*smallTable, small);
  // Allowing extra columns or raising limits never refuses more, nor reads differently.
  if (strictTable) requireCsv(openTable && same(*strictTable, *openTable), "extra columns allowed changed the table");
  if (smallTable) requireCsv(openTable && same(*smallTable, *openTable), "higher limits changed the table");
  return strictTable ? Outcome::accepted : Outcome::rejected;
}

}  // namespace mbobs_fuzz
