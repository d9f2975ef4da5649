#include "mbobs/csv_table.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <new>
#include <stdexcept>
#include <system_error>
#include <unordered_map>

#include <unistd.h>

#include "mbobs/json_reader.hpp"
#include "mbobs/text.hpp"
#include "regular_file.hpp"

namespace mbobs {
namespace {

constexpr std::size_t kShownChars = 40;  // of a cell quoted in a message
constexpr std::size_t kListedColumns = 30;

std::string toString(std::size_t n) { return std::to_string(n); }

/// Shortest text that reads back as the same double; no locale.
std::string formatNumber(double x) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, x);
  return std::string(buffer, result.ptr);
}

/// A cell or name as shown in a message (control and non-ASCII bytes escaped: a binary file
/// must not print garbage on the terminal; long text cut).
std::string quote(std::string_view text) { return quoteBytes(text, kShownChars); }

/// A column name as shown in a message (names are printable: checked in the header).
std::string shownName(std::string_view name) {
  if (name.size() <= kShownChars) return std::string(name);
  return std::string(name.substr(0, kShownChars)) + "...";
}

std::string listNames(const std::vector<std::string>& names) {
  std::string out;
  const std::size_t listed = std::min(names.size(), kListedColumns);
  for (std::size_t i = 0; i < listed; ++i) {
    if (i > 0) out += ", ";
    out += shownName(names[i]);
  }
  if (names.size() > listed) out += ", ... (" + toString(names.size()) + " columns)";
  return out;
}

bool isBlank(char c) { return c == ' ' || c == '\t'; }

std::string_view trim(std::string_view text) {
  while (!text.empty() && isBlank(text.front())) text.remove_prefix(1);
  while (!text.empty() && isBlank(text.back())) text.remove_suffix(1);
  return text;
}

bool blankLine(std::string_view line) { return trim(line).empty(); }

enum class NumberStatus { ok, notANumber, outOfRange, notFinite };

/// A whole cell as a decimal number: std::from_chars (locale-independent), an optional '+'.
NumberStatus parseNumber(std::string_view cell, double& value) {
  if (cell.size() > 1 && cell[0] == '+' && cell[1] != '-' && cell[1] != '+') cell.remove_prefix(1);
  const char* begin = cell.data();
  const char* end = begin + cell.size();
  const auto result = std::from_chars(begin, end, value, std::chars_format::general);
  if (result.ec == std::errc::invalid_argument || result.ptr != end) return NumberStatus::notANumber;
  if (result.ec == std::errc::result_out_of_range) return NumberStatus::outOfRange;
  if (!std::isfinite(value)) return NumberStatus::notFinite;
  return NumberStatus::ok;
}

class TextLines final : public CsvLines {
public:
  TextLines(std::string_view text, std::string file, const CsvLimits& limits)
      : CsvLines(std::move(file), limits), text_(text) {}
  bool next(std::string_view& line) override {
    if (position_ >= text_.size()) return false;
    const std::size_t end = text_.find('\n', position_);
    const std::size_t stop = end == std::string_view::npos ? text_.size() : end;
    const std::size_t maxLineBytes = limits_.maxLineBytes;
    if (stop - position_ > maxLineBytes + 1 || (stop - position_ == maxLineBytes + 1 && text_[stop - 1] != '\r'))
      tooLong();
    line = text_.substr(position_, stop - position_);
    position_ = end == std::string_view::npos ? text_.size() : end + 1;
    ++lineNumber_;
    return true;
  }

private:
  std::string_view text_;
  std::size_t position_ = 0;
};

class FileLines final : public CsvLines {
public:
  FileLines(std::FILE* stream, std::string file, const CsvLimits& limits)
      : CsvLines(std::move(file), limits), stream_(stream), buffer_(1 << 16) {}
  ~FileLines() override { std::fclose(stream_); }
  bool next(std::string_view& line) override {
    const std::size_t maxLineBytes = limits_.maxLineBytes;
    line_.clear();
    bool any = false;
    for (;;) {
      if (position_ == filled_) {
        filled_ = std::fread(buffer_.data(), 1, buffer_.size(), stream_);
        position_ = 0;
        if (filled_ == 0) {
          if (std::ferror(stream_))
            throw InputError(file_ + ":" + toString(lineNumber_ + 1) + ": cannot read: " + std::strerror(errno));
          if (!any) return false;
          break;
        }
      }
      any = true;
      const char* start = buffer_.data() + position_;
      const auto* newline = static_cast<const char*>(std::memchr(start, '\n', filled_ - position_));
      const std::size_t count = newline == nullptr ? filled_ - position_ : static_cast<std::size_t>(newline - start);
      if (line_.size() + count > maxLineBytes + 1) tooLong();  // +1: a '\r' before the '\n'
      line_.append(start, count);
      position_ += count;
      if (newline != nullptr) {
        ++position_;
        break;
      }
    }
    if (line_.size() == maxLineBytes + 1 && line_.back() != '\r') tooLong();
    ++lineNumber_;
    line = line_;
    return true;
  }

private:
  std::FILE* stream_;
  std::vector<char> buffer_;
  std::size_t position_ = 0;
  std::size_t filled_ = 0;
  std::string line_;
};

/// What the reader does with one column of the header.
struct ColumnRule {
  CsvCells cells = CsvCells::numbers;
  bool isTime = false;
};

}  // namespace

/// Fills a CsvTable from lines (a friend of CsvTable).
class CsvTableReader {
public:
  CsvTableReader(CsvLines& lines, const std::string& file, const CsvSchema& schema)
      : lines_(lines), file_(file), schema_(schema) {}

  CsvTable read() {
    table_.file_ = file_;
    std::string_view header;
    if (!firstLine(header)) {
      failFile("empty file: expected a header line naming the columns (" + schemaNames() + ")");
    }
    readHeader(header);
    readRows();
    return std::move(table_);
  }

private:
  [[noreturn]] void failFile(const std::string& what) const { throw InputError(file_ + ": " + what); }
  [[noreturn]] void failLine(std::size_t line, const std::string& what) const {
    throw InputError(file_ + ":" + toString(line) + ": " + what);
  }
  [[noreturn]] void failField(std::size_t line, std::size_t field, const std::string& what) const {
    throw InputError(file_ + ":" + toString(line) + ":" + toString(field) + ": " + what);
  }
  [[noreturn]] void failCell(std::size_t line, std::size_t field, const std::string& what) const {
    failField(line, field, "column '" + shownName(table_.names_[field - 1]) + "': " + what);
  }

  std::string schemaNames() const {
    std::vector<std::string> names{schema_.timeColumn};
    for (const auto& c : schema_.columns)
      if (c.required) names.push_back(c.name);
    if (names.size() < 1 + schema_.columns.size()) names.push_back("...");
    return listNames(names);
  }

  static std::string_view withoutLineEnd(std::string_view line) {
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    return line;
  }

  /// The header line (BOM and CR removed). False if the file has no line that is not blank.
  bool firstLine(std::string_view& header) {
    std::string_view line;
    if (!lines_.next(line)) return false;
    line = withoutLineEnd(line);
    if (line.substr(0, 3) == "\xEF\xBB\xBF") line.remove_prefix(3);
    if (!blankLine(line)) {
      header = line;
      return true;
    }
    while (lines_.next(line))
      if (!blankLine(withoutLineEnd(line)))
        failLine(1, "expected a header line naming the columns (" + schemaNames() + "), got an empty line");
    return false;
  }

  std::vector<std::string_view> split(std::string_view line) const {
    std::vector<std::string_view> cells;
    std::size_t start = 0;
    for (;;) {
      const std::size_t comma = line.find(',', start);
      cells.push_back(trim(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
      if (comma == std::string_view::npos) break;
      start = comma + 1;
    }
    return cells;
  }

  void readHeader(std::string_view line) {
    lines_.checkColumns(line);
    const std::vector<std::string_view> cells = split(line);
    refuseHeaderless(line, cells);
    const auto fieldOf = readColumnNames(cells);
    assignRules(cells, fieldOf);
    table_.values_.assign(cells.size(), {});
    table_.mask_.assign(cells.size(), {});
  }

  /// A first line of numbers (the header is missing), or one cell holding ';' or tabs (another
  /// separator).
  void refuseHeaderless(std::string_view line, const std::vector<std::string_view>& cells) const {
    bool allNumbers = true;
    for (const auto cell : cells) {
      double x = 0.0;
      if (cell.empty() || parseNumber(cell, x) == NumberStatus::notANumber) allNumbers = false;
    }
    if (allNumbers)
      failLine(1, "expected a header line naming the columns (" + schemaNames() + "), got a line of numbers " +
                      quote(line) + " (the first line must name the columns)");
    if (cells.size() == 1 && (cells[0].find(';') != std::string_view::npos || cells[0].find('\t') != std::string_view::npos))
      failLine(1, "expected columns separated by ',', got one column " + quote(cells[0]) +
                      " (is the file separated by ';' or tabs?)");
  }

  /// The header's names into table_.names_, each printable, unquoted and given once; returns
  /// name → field (from 1).
  std::unordered_map<std::string_view, std::size_t> readColumnNames(const std::vector<std::string_view>& cells) {
    std::unordered_map<std::string_view, std::size_t> fieldOf;
    for (std::size_t i = 0; i < cells.size(); ++i) {
      const std::string_view name = cells[i];
      const std::size_t field = i + 1;
      if (name.empty())
        failField(1, field, std::string("expected a column name, got an empty cell") +
                                (field == cells.size() && field > 1 ? " (a ',' at the end of the line?)" : ""));
      if (name.front() == '"' || name.front() == '\'')
        failField(1, field, "expected a column name without quotes (quoted cells are not read), got " + quote(name));
      for (const char c : name)
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
          failField(1, field, "expected a column name (printable text), got " + quote(name) + " (is this a CSV table?)");
      const auto [it, inserted] = fieldOf.emplace(name, field);
      if (!inserted)
        failField(1, field, "column '" + shownName(name) + "' given twice (also field " + toString(it->second) + ")");
      table_.names_.emplace_back(name);
    }
    return fieldOf;
  }

  /// Every column of the schema: where it is, and what its cells may hold; a required one
  /// missing, or an unknown one (unless extra columns are allowed), refused with a did-you-mean.
  void assignRules(const std::vector<std::string_view>& cells,
                   const std::unordered_map<std::string_view, std::size_t>& fieldOf) {
    rules_.assign(cells.size(), ColumnRule{});
    std::vector<bool> known(cells.size(), false);
    auto locate = [&](const std::string& name, bool required, const std::string& meaning) -> std::size_t {
      const auto it = fieldOf.find(name);
      if (it != fieldOf.end()) return it->second;
      if (required) {
        std::string message = "missing required column '" + name + "'";
        if (!meaning.empty()) message += " (" + meaning + ")";
        const std::string nearest = JsonReader::nearest(name, table_.names_);
        if (!nearest.empty()) message += "; did you mean '" + shownName(nearest) + "'?";
        message += " (the header has: " + listNames(table_.names_) + ")";
        failLine(1, message);
      }
      return 0;
    };
    const std::size_t timeField = locate(schema_.timeColumn, true, schema_.timeMeaning);
    table_.timeColumn_ = timeField - 1;
    rules_[timeField - 1] = {CsvCells::numbers, true};
    known[timeField - 1] = true;
    for (const auto& spec : schema_.columns) {
      const std::size_t field = locate(spec.name, spec.required, spec.meaning);
      if (field == 0) continue;
      rules_[field - 1] = {spec.cells, false};
      known[field - 1] = true;
    }
    for (std::size_t i = 0; i < cells.size(); ++i) {
      if (known[i]) continue;
      if (schema_.extraColumnsAllowed) {
        rules_[i] = {CsvCells::ignored, false};
        continue;
      }
      std::vector<std::string> absent;  // schema columns the header lacks: the likely intended ones
      std::vector<std::string> all{schema_.timeColumn};
      for (const auto& spec : schema_.columns) {
        all.push_back(spec.name);
        if (fieldOf.find(spec.name) == fieldOf.end()) absent.push_back(spec.name);
      }
      std::string message = "unknown column '" + shownName(cells[i]) + "'";
      const std::string nearest = JsonReader::nearest(std::string(cells[i].substr(0, 256)), absent);
      if (!nearest.empty()) message += "; did you mean '" + nearest + "'?";
      message += " (expected columns: " + listNames(all) + ")";
      failField(1, i + 1, message);
    }
  }

  void readRows() {
    const std::size_t columns = table_.names_.size();
    std::size_t pendingEmpty = 0;  // the first empty line after the last row, if any
    std::string_view line;
    while (lines_.next(line)) {
      const std::size_t lineNumber = lines_.lineNumber();
      line = withoutLineEnd(line);
      if (blankLine(line)) {
        if (pendingEmpty == 0) pendingEmpty = lineNumber;
        continue;
      }
      if (pendingEmpty != 0)
        failLine(pendingEmpty, "expected a row of " + toString(columns) +
                                   " cells, got an empty line (empty lines are allowed only at the end of the file)");
      if (table_.times_.size() == 0) table_.firstDataLine_ = lineNumber;
      lines_.checkRow(table_.times_.size(), columns);
      const std::size_t count = static_cast<std::size_t>(std::count(line.begin(), line.end(), ',')) + 1;
      if (count != columns)
        failLine(lineNumber, "expected " + toString(columns) + " cells (one per column of the header), got " +
                                 toString(count));
      readRow(line, lineNumber);
    }
    if (table_.times_.empty())
      failFile("expected at least one row of data after the header (line 1), got none");
  }

  void readRow(std::string_view line, std::size_t lineNumber) {
    std::size_t start = 0;
    for (std::size_t c = 0; c < rules_.size(); ++c) {
      const std::size_t comma = line.find(',', start);
      const std::string_view cell =
          trim(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
      start = comma + 1;
      const ColumnRule& rule = rules_[c];
      const std::size_t field = c + 1;
      double x = 0.0;
      if (cell.empty() || rule.cells == CsvCells::ignored) {
        if (rule.isTime)
          failCell(lineNumber, field, "expected a time (a finite number of seconds), got an empty cell");
        if (rule.cells == CsvCells::numbers)
          failCell(lineNumber, field, "expected a number (this column has no empty cells), got an empty cell");
        table_.values_[c].push_back(0.0);
        table_.mask_[c].push_back(0);
        continue;
      }
      const std::string emptyHint =
          rule.cells == CsvCells::numbersOrEmpty && !rule.isTime ? "; leave the cell empty for no reading" : "";
      switch (parseNumber(cell, x)) {
        case NumberStatus::ok:
          break;
        case NumberStatus::notANumber:
          failCell(lineNumber, field, "expected a number, got " + quote(cell));
        case NumberStatus::outOfRange:
          failCell(lineNumber, field, "expected a finite number, got " + quote(cell) + " (beyond the range of a double)");
        case NumberStatus::notFinite:
          failCell(lineNumber, field, "expected a finite number, got " + quote(cell) +
                                          " (NaN and Inf are not readings" + emptyHint + ")");
      }
      if (rule.isTime && !table_.times_.empty()) {
        const double previous = table_.times_.back();
        if (x <= previous) {
          const std::string after = "expected a time after t = " + formatNumber(previous) + " s (line " +
                                    toString(table_.line(table_.times_.size() - 1)) + "), got " + formatNumber(x);
          failCell(lineNumber, field, after + (x == previous ? " again (a repeated instant)" : " (time goes backwards)"));
        }
      }
      table_.values_[c].push_back(x);
      table_.mask_[c].push_back(1);
    }
    table_.times_.push_back(table_.values_[table_.timeColumn_].back());
  }

  CsvLines& lines_;
  const std::string& file_;
  const CsvSchema& schema_;
  CsvTable table_;
  std::vector<ColumnRule> rules_;
};

namespace {

CsvTable readGuarded(CsvLines& lines, const std::string& file, const CsvSchema& schema) {
  try {
    if (schema.limits.maxColumns == 0 || schema.limits.maxRows == 0 || schema.limits.maxCells == 0)
      throw InputError(file + ": CSV limits must be positive");
    return CsvTableReader(lines, file, schema).read();
  } catch (const InputError&) {
    throw;
  } catch (const std::bad_alloc&) {
    throw InputError(file + ": out of memory while reading the table (lower the size of the file)");
  } catch (const std::length_error&) {
    throw InputError(file + ": out of memory while reading the table (lower the size of the file)");
  }
}

}  // namespace

CsvSchema& CsvSchema::require(std::string name, CsvCells cells, std::string meaning) {
  columns.push_back({std::move(name), true, cells, std::move(meaning)});
  return *this;
}

CsvSchema& CsvSchema::allow(std::string name, CsvCells cells, std::string meaning) {
  columns.push_back({std::move(name), false, cells, std::move(meaning)});
  return *this;
}

CsvTable::CsvTable() = default;
CsvTable::~CsvTable() = default;
CsvTable::CsvTable(const CsvTable&) = default;
CsvTable::CsvTable(CsvTable&&) noexcept = default;
CsvTable& CsvTable::operator=(const CsvTable&) = default;
CsvTable& CsvTable::operator=(CsvTable&&) noexcept = default;

bool CsvTable::has(std::string_view name) const {
  return std::find(names_.begin(), names_.end(), name) != names_.end();
}

std::size_t CsvTable::column(std::string_view name) const {
  const auto it = std::find(names_.begin(), names_.end(), name);
  if (it != names_.end()) return static_cast<std::size_t>(it - names_.begin());
  std::string message = file_ + ": no column '" + std::string(name) + "' in the table";
  const std::string nearest = JsonReader::nearest(std::string(name), names_);
  if (!nearest.empty()) message += "; did you mean '" + nearest + "'?";
  throw InputError(message + " (columns: " + listNames(names_) + ")");
}

bool CsvTable::present(std::size_t row, std::size_t c) const { return mask_.at(c).at(row) != 0; }

double CsvTable::value(std::size_t row, std::size_t c) const {
  if (!present(row, c))
    throw InputError(file_ + ":" + toString(line(row)) + ":" + toString(c + 1) + ": column '" + shownName(names_[c]) +
                     "': expected a number, got an empty cell");
  return values_[c][row];
}

std::optional<double> CsvTable::reading(std::size_t row, std::size_t c) const {
  if (!present(row, c)) return std::nullopt;
  return values_[c][row];
}

std::span<const double> CsvTable::values(std::size_t c) const { return values_.at(c); }

std::span<const std::uint8_t> CsvTable::mask(std::size_t c) const { return mask_.at(c); }

std::optional<std::size_t> CsvTable::rowAtOrBefore(double t) const {
  const auto it = std::upper_bound(times_.begin(), times_.end(), t);
  if (it == times_.begin()) return std::nullopt;
  return static_cast<std::size_t>(it - times_.begin()) - 1;
}

CsvLines::CsvLines(std::string file, const CsvLimits& limits) : file_(std::move(file)), limits_(limits) {}
CsvLines::~CsvLines() = default;

void CsvLines::tooLong() const {
  throw InputError(file_ + ":" + toString(lineNumber_ + 1) + ": expected a line of at most " +
                   toString(limits_.maxLineBytes) + " bytes, got a longer one (is this a CSV table?)");
}

void CsvLines::checkColumns(std::string_view header) const {
  const std::size_t count = static_cast<std::size_t>(std::count(header.begin(), header.end(), ',')) + 1;
  if (count > limits_.maxColumns)
    throw InputError(file_ + ":" + toString(lineNumber_) + ": expected at most " + toString(limits_.maxColumns) +
                     " columns, got " + toString(count));
}

void CsvLines::checkRow(std::size_t rows, std::size_t columns) const {
  const std::string at = file_ + ":" + toString(lineNumber_) + ": ";
  if (rows >= limits_.maxRows)
    throw InputError(at + "expected at most " + toString(limits_.maxRows) + " rows (the limit of a table), got more");
  if (columns > 0 && rows + 1 > limits_.maxCells / columns)
    throw InputError(at + "expected at most " + toString(limits_.maxCells) +
                     " cells (the limit of a table), got more at row " + toString(rows + 1));
}

std::unique_ptr<CsvLines> CsvLines::open(const std::filesystem::path& file, const CsvLimits& limits,
                                         const std::string& cannotOpen) {
  const std::string name = file.string();
  const int fd = detail::openRegularFile(name, cannotOpen);
  std::FILE* stream = ::fdopen(fd, "rb");
  if (stream == nullptr) {
    ::close(fd);
    throw InputError(name + ": cannot read: " + std::string(std::strerror(errno)));
  }
  try {
    return std::make_unique<FileLines>(stream, name, limits);
  } catch (...) {
    std::fclose(stream);
    throw InputError(name + ": out of memory while opening the file");
  }
}

std::unique_ptr<CsvLines> CsvLines::text(std::string_view text, std::string file, const CsvLimits& limits) {
  return std::make_unique<TextLines>(text, std::move(file), limits);
}

CsvTable readCsvTable(const std::filesystem::path& file, const CsvSchema& schema) {
  const std::unique_ptr<CsvLines> lines = CsvLines::open(file, schema.limits);
  return readGuarded(*lines, file.string(), schema);
}

CsvTable parseCsvTable(std::string_view text, const std::string& file, const CsvSchema& schema) {
  TextLines lines(text, file, schema.limits);
  return readGuarded(lines, file, schema);
}

void requireCoverage(const CsvTable& table, double t0, double t1, double tolerance) {
  if (!(std::isfinite(t0) && std::isfinite(t1) && t0 <= t1 && tolerance >= 0.0))
    throw InputError(table.file() + ": expected an interval t0 <= t1 to cover, got [" + formatNumber(t0) + ", " +
                     formatNumber(t1) + "]");
  if (table.rows() == 0) throw InputError(table.file() + ": expected rows up to t = " + formatNumber(t1) + " s, got none");
  const double first = table.times().front();
  const double last = table.times().back();
  if (first > t0 + tolerance)
    throw InputError(table.file() + ": the log starts at t = " + formatNumber(first) + " s (line " +
                     toString(table.line(0)) + "), after the experiment does: expected a row at t = " +
                     formatNumber(t0) + " s or before");
  if (last < t1 - tolerance)
    throw InputError(table.file() + ": the log ends at t = " + formatNumber(last) + " s (line " +
                     toString(table.line(table.rows() - 1)) + "), before the experiment does: expected rows up to t = " +
                     formatNumber(t1) + " s (the log is shorter than the experiment)");
}

}  // namespace mbobs
