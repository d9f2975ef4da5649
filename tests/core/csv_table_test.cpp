// The strict CSV table reader (core/include/mbobs/csv_table.hpp): every refusal of the catalogue
// in docs/errors.md ("CSV tables") with its exact message (file, line, field, column name, what
// was expected, what was found), read from small files written into a temporary folder; and what
// is tolerated (CRLF, trailing empty lines, a byte-order mark, spaces), the presence mask of empty
// cells, the limits, and that reading a file in chunks gives the same table as reading the text.
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <string>

#include <catch2/catch.hpp>

#include "mbobs/csv_table.hpp"

namespace {

namespace fs = std::filesystem;
using mbobs::CsvCells;
using mbobs::CsvSchema;
using mbobs::CsvTable;

struct TempFolder {
  fs::path path;
  TempFolder() {
    std::random_device seed;
    path = fs::temp_directory_path() /
           ("mbobs-csv-test-" + std::to_string(::getpid()) + "-" + std::to_string(seed()));
    fs::create_directories(path);
  }
  ~TempFolder() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  TempFolder(const TempFolder&) = delete;
  TempFolder& operator=(const TempFolder&) = delete;

  /// Writes `text` byte for byte to path/name and returns that path.
  fs::path write(const std::string& name, const std::string& text) const {
    const fs::path file = path / name;
    std::ofstream out(file, std::ios::binary);
    out << text;
    return file;
  }
};

/// The schema of a small vehicle-like log: time, a steering input, GPS east that may be empty,
/// and an optional wheel speed that may be empty.
CsvSchema logSchema() {
  CsvSchema schema;
  schema.require("steer", CsvCells::numbers, "steering angle in rad");
  schema.require("gps_x", CsvCells::numbersOrEmpty, "GPS east position in m");
  schema.allow("wheel", CsvCells::numbersOrEmpty);
  return schema;
}

/// The message of the InputError that `read` throws; fails the test if it throws none or
/// another type.
std::string rejection(const std::function<void()>& read) {
  try {
    read();
  } catch (const mbobs::InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    FAIL("threw something other than InputError: " << e.what());
  } catch (...) {
    FAIL("threw something that is not a std::exception");
  }
  FAIL("accepted a table that should be refused");
  return {};
}

/// The message for `text` written to a file called `name` (the message names the file).
std::string refusal(const TempFolder& folder, const std::string& name, const std::string& text,
                    const CsvSchema& schema = logSchema()) {
  const fs::path file = folder.write(name, text);
  const std::string fromFile = rejection([&] { mbobs::readCsvTable(file, schema); });
  // The same text in memory is refused with the same message.
  const std::string fromText = rejection([&] { mbobs::parseCsvTable(text, file.string(), schema); });
  CHECK(fromText == fromFile);
  return fromFile;
}

}  // namespace

TEST_CASE("csv: a valid log is read with its mask of empty cells", "[csv]") {
  TempFolder folder;
  const fs::path file = folder.write("log.csv",
                                     "t,steer,gps_x,wheel\n"
                                     "0,0.1,5,\n"
                                     "0.004,+0.2,,12.5\n"
                                     "8e-3, -1.5e-1 ,\t7.25,1E1\n");
  const CsvTable table = mbobs::readCsvTable(file, logSchema());
  REQUIRE(table.rows() == 3);
  REQUIRE(table.columns() == std::vector<std::string>{"t", "steer", "gps_x", "wheel"});
  CHECK(table.file() == file.string());
  CHECK(table.timeColumn() == 0);
  CHECK(table.times()[0] == 0.0);
  CHECK(table.times()[1] == 0.004);
  CHECK(table.times()[2] == 0.008);
  const std::size_t steer = table.column("steer"), gps = table.column("gps_x"), wheel = table.column("wheel");
  CHECK(table.value(1, steer) == 0.2);
  CHECK(table.value(2, steer) == -0.15);
  CHECK(table.present(0, gps));
  CHECK_FALSE(table.present(1, gps));
  CHECK_FALSE(table.reading(1, gps).has_value());
  CHECK(table.reading(2, gps).value() == 7.25);
  CHECK(table.value(2, wheel) == 10.0);
  CHECK(table.mask(wheel)[0] == 0);
  CHECK(table.mask(wheel)[1] == 1);
  CHECK(table.line(0) == 2);
  CHECK(table.line(2) == 4);
  // An empty cell has no value: asking for one names where the reading is missing.
  CHECK(rejection([&] { (void)table.value(1, gps); }) ==
        file.string() + ":3:3: column 'gps_x': expected a number, got an empty cell");
  CHECK(rejection([&] { (void)table.column("gpsx"); }) ==
        file.string() + ": no column 'gpsx' in the table; did you mean 'gps_x'? (columns: t, steer, gps_x, wheel)");
  // Zero-order hold lookups.
  CHECK_FALSE(table.rowAtOrBefore(-0.001).has_value());
  CHECK(table.rowAtOrBefore(0.0).value() == 0);
  CHECK(table.rowAtOrBefore(0.005).value() == 1);
  CHECK(table.rowAtOrBefore(1.0).value() == 2);
}

TEST_CASE("csv: tolerated: CRLF, byte-order mark, trailing empty lines, no final newline", "[csv]") {
  TempFolder folder;
  const CsvTable plain = mbobs::readCsvTable(folder.write("a.csv", "t,steer,gps_x\n0,1,2\n1,3,\n"), logSchema());
  const CsvTable crlf =
      mbobs::readCsvTable(folder.write("b.csv", "\xEF\xBB\xBFt,steer,gps_x\r\n0,1,2\r\n1,3,\r\n\r\n\n  \n"), logSchema());
  const CsvTable unterminated = mbobs::readCsvTable(folder.write("c.csv", "t,steer,gps_x\n0,1,2\n1,3,"), logSchema());
  for (const CsvTable* table : {&crlf, &unterminated}) {
    REQUIRE(table->rows() == plain.rows());
    CHECK(table->columns() == plain.columns());
    for (std::size_t c = 0; c < plain.columns().size(); ++c) {
      CHECK(std::vector<double>(table->values(c).begin(), table->values(c).end()) ==
            std::vector<double>(plain.values(c).begin(), plain.values(c).end()));
      CHECK(std::vector<int>(table->mask(c).begin(), table->mask(c).end()) ==
            std::vector<int>(plain.mask(c).begin(), plain.mask(c).end()));
    }
  }
  CHECK_FALSE(plain.has("wheel"));  // optional and absent
}

TEST_CASE("csv: a file read in chunks gives the same table as its text", "[csv]") {
  // Longer than the reader's 64 KiB buffer, so lines straddle buffer boundaries.
  std::string text = "t,steer,gps_x,wheel\r\n";
  for (int i = 0; i < 8000; ++i) {
    text += std::to_string(i * 0.004) + "," + std::to_string(std::sin(i * 0.01)) + ",";
    if (i % 5 == 0) text += std::to_string(i * 0.1);
    // Appended piece by piece: GCC 12 -O2 warns (-Wrestrict, falsely) on "," + std::string.
    text += ',';
    text += std::to_string(i);
    text += i % 2 == 0 ? "\r\n" : "\n";
  }
  REQUIRE(text.size() > 3 * 65536);
  TempFolder folder;
  const CsvTable fromFile = mbobs::readCsvTable(folder.write("long.csv", text), logSchema());
  const CsvTable fromText = mbobs::parseCsvTable(text, "long.csv", logSchema());
  REQUIRE(fromFile.rows() == 8000);
  REQUIRE(fromText.rows() == 8000);
  for (std::size_t c = 0; c < 4; ++c) {
    CHECK(std::equal(fromFile.values(c).begin(), fromFile.values(c).end(), fromText.values(c).begin()));
    CHECK(std::equal(fromFile.mask(c).begin(), fromFile.mask(c).end(), fromText.mask(c).begin()));
  }
  CHECK(fromFile.value(7999, 3) == 7999.0);
  CHECK(fromFile.reading(7995, 2).value() == Approx(799.5));
  CHECK_FALSE(fromFile.present(7999, 2));
}

TEST_CASE("csv: extra columns are refused unless the schema allows them", "[csv]") {
  TempFolder folder;
  const std::string text = "t,steer,gps_x,truth_x\n0,1,2,3\n1,1,,\n";
  CHECK(refusal(folder, "log.csv", text) ==
        (folder.path / "log.csv").string() +
            ":1:4: unknown column 'truth_x' (expected columns: t, steer, gps_x, wheel)");
  // A misspelt optional column is not silently ignored.
  CHECK(refusal(folder, "misspelt.csv", "t,steer,gps_x,whel\n0,1,2,3\n") ==
        (folder.path / "misspelt.csv").string() +
            ":1:4: unknown column 'whel'; did you mean 'wheel'? (expected columns: t, steer, gps_x, wheel)");
  // Allowed, a column the schema does not name is not read: any text (a logger's notes), no cell present.
  CsvSchema open = logSchema();
  open.extraColumnsAllowed = true;
  const CsvTable table = mbobs::readCsvTable(folder.path / "log.csv", open);
  CHECK_FALSE(table.present(0, table.column("truth_x")));
  CHECK_FALSE(table.present(1, table.column("truth_x")));
  const std::string notes = "t,steer,gps_x,driver note\n0,1,2,lap 1 / wet\n1,1,,\n";
  {
    std::ofstream(folder.path / "notes.csv") << notes;
  }
  CHECK(mbobs::readCsvTable(folder.path / "notes.csv", open).rows() == 2);
}

TEST_CASE("csv: refused: a missing file or a folder", "[csv]") {
  TempFolder folder;
  const fs::path missing = folder.path / "nowhere.csv";
  CHECK(rejection([&] { mbobs::readCsvTable(missing, logSchema()); }) ==
        missing.string() + ": cannot read: No such file or directory");
  CHECK(rejection([&] { mbobs::readCsvTable(folder.path, logSchema()); }) ==
        folder.path.string() + ": cannot read: it is a folder, not a file");
}

TEST_CASE("csv: refused at once: a device or a FIFO where a file is expected", "[csv]") {
  // A FIFO without a writer: refused, not waited on (open() itself would block).
  TempFolder folder;
  const fs::path fifo = folder.path / "log.csv";
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  CHECK(rejection([&] { mbobs::readCsvTable(fifo, logSchema()); }) ==
        fifo.string() + ": cannot read: it is not a regular file (a FIFO)");
  // Read to its end, /dev/zero would only stop at the line-length limit, /dev/urandom at the row one.
  CHECK(rejection([&] { mbobs::readCsvTable("/dev/urandom", logSchema()); }) ==
        "/dev/urandom: cannot read: it is not a regular file (a character device)");
}

TEST_CASE("csv: refused: an empty file, or one with only empty lines", "[csv]") {
  TempFolder folder;
  const std::string f = (folder.path / "empty.csv").string();
  const std::string expected = f + ": empty file: expected a header line naming the columns (t, steer, gps_x, ...)";
  CHECK(refusal(folder, "empty.csv", "") == expected);
  CHECK(refusal(folder, "empty.csv", "\n\r\n  \n") == expected);
  CHECK(refusal(folder, "empty.csv", "\xEF\xBB\xBF") == expected);
}

TEST_CASE("csv: refused: a missing header", "[csv]") {
  TempFolder folder;
  const std::string f = (folder.path / "log.csv").string();
  CHECK(refusal(folder, "log.csv", "0,1,2\n1,2,3\n") ==
        f + ":1: expected a header line naming the columns (t, steer, gps_x, ...), got a line of numbers \"0,1,2\" "
            "(the first line must name the columns)");
  CHECK(refusal(folder, "log.csv", "\nt,steer,gps_x\n0,1,2\n") ==
        f + ":1: expected a header line naming the columns (t, steer, gps_x, ...), got an empty line");
}

TEST_CASE("csv: refused: a missing required column, with what the header has and the nearest name", "[csv]") {
  TempFolder folder;
  const std::string f = (folder.path / "log.csv").string();
  CHECK(refusal(folder, "log.csv", "t,steer,gpsx\n0,1,2\n") ==
        f + ":1: missing required column 'gps_x' (GPS east position in m); did you mean 'gpsx'? "
            "(the header has: t, steer, gpsx)");
  CHECK(refusal(folder, "log.csv", "time,steer,gps_x\n0,1,2\n") ==
        f + ":1: missing required column 't' (time in s); did you mean 'time'? (the header has: time, steer, gps_x)");
  CHECK(refusal(folder, "log.csv", "t,gps_x\n0,1\n") ==
        f + ":1: missing required column 'steer' (steering angle in rad) (the header has: t, gps_x)");
}

TEST_CASE("csv: refused: a column given twice, an empty, quoted or unprintable name", "[csv]") {
  TempFolder folder;
  const std::string f = (folder.path / "log.csv").string();
  CHECK(refusal(folder, "log.csv", "t,steer,gps_x,steer\n0,1,2,3\n") == f + ":1:4: column 'steer' given twice (also field 2)");
  CHECK(refusal(folder, "log.csv", "t,,steer,gps_x\n0,1,2,3\n") == f + ":1:2: expected a column name, got an empty cell");
  CHECK(refusal(folder, "log.csv", "t,steer,gps_x,\n0,1,2,\n") ==
        f + ":1:4: expected a column name, got an empty cell (a ',' at the end of the line?)");
  CHECK(refusal(folder, "log.csv", "\"t\",steer,gps_x\n0,1,2\n") ==
        f + ":1:1: expected a column name without quotes (quoted cells are not read), got \"\\\"t\\\"\"");
  CHECK(refusal(folder, "log.csv", std::string("t,st\x01\x7f", 6) + "er\n0,1\n") ==
        f + ":1:2: expected a column name (printable text), got \"st\\x01\\x7fer\" (is this a CSV table?)");
}

TEST_CASE("csv: refused: a file separated by semicolons or tabs", "[csv]") {
  TempFolder folder;
  const std::string f = (folder.path / "log.csv").string();
  CHECK(refusal(folder, "log.csv", "t;steer;gps_x\n0;1;2\n") ==
        f + ":1: expected columns separated by ',', got one column \"t;steer;gps_x\" (is the file separated by ';' or tabs?)");
  CHECK(refusal(folder, "log.csv", "t\tsteer\tgps_x\n0\t1\t2\n") ==
        f + ":1: expected columns separated by ',', got one column \"t\\x09steer\\x09gps_x\" (is the file separated by ';' or tabs?)");
}

TEST_CASE("csv: refused: a row with another number of cells than the header", "[csv]") {
  TempFolder folder;
  const std::string f = (folder.path / "log.csv").string();
  CHECK(refusal(folder, "log.csv", "t,steer,gps_x\n0,1,2\n0.1,2\n") ==
        f + ":3: expected 3 cells (one per column of the header), got 2");
  // A decimal comma makes one cell two.
  CHECK(refusal(folder, "log.csv", "t,steer,gps_x\n0,1,5\n0.1,2,5,5\n") ==
        f + ":3: expected 3 cells (one per column of the header), got 4");
}

TEST_CASE("csv: refused: a cell that is not a number", "[csv]") {
  TempFolder folder;
  const std::string f = (folder.path / "log.csv").string();
  CHECK(refusal(folder, "log.csv", "t,steer,gps_x\n0,1,2\n0.1,1.2.3,2\n") ==
        f + ":3:2: column 'steer': expected a number, got \"1.2.3\"");
  CHECK(refusal(folder, "log.csv", "t,steer,gps_x\n0,abc,2\n") == f + ":2:2: column 'steer': expected a number, got \"abc\"");
  CHECK(refusal(folder, "log.csv", "t,steer,gps_x\n0,1,\"2\"\n") ==
        f + ":2:3: column 'gps_x': expected a number, got \"\\\"2\\\"\"");
  CHECK(refusal(folder, "log.csv", "t,steer,gps_x\n0,0x10,2\n") == f + ":2:2: column 'steer': expected a number, got \"0x10\"");
  CHECK(refusal(folder, "log.csv", "t,steer,gps_x\n0,++1,2\n") == f + ":2:2: column 'steer': expected a number, got \"++1\"");
  CHECK(refusal(folder, "log.csv", "t,steer,gps_x\n0,1 2,2\n") == f + ":2:2: column 'steer': expected a number, got \"1 2\"");
  const std::string garbage(100, '\x9c');
  CHECK(refusal(folder, "log.csv", "t,steer,gps_x\n0,1," + garbage + "\n") ==
        f + ":2:3: column 'gps_x': expected a number, got \"" + [] {
          std::string shown;
          for (int i = 0; i < 40; ++i) shown += "\\x9c";
          return shown;
        }() + "\"... (100 bytes)");
}

TEST_CASE("csv: refused: NaN, Inf and numbers beyond the range of a double", "[csv]") {
  TempFolder folder;
  const std::string f = (folder.path / "log.csv").string();
  for (const std::string text : {"nan", "NaN", "-nan", "inf", "-Inf", "infinity", "nan(0x1)"}) {
    CHECK(refusal(folder, "log.csv", "t,steer,gps_x\n0,1,2\n1," + text + ",2\n") ==
          f + ":3:2: column 'steer': expected a finite number, got \"" + text + "\" (NaN and Inf are not readings)");
    // In a column that may be empty, the message says how to write "no reading".
    CHECK(refusal(folder, "log.csv", "t,steer,gps_x\n0,1," + text + "\n") ==
          f + ":2:3: column 'gps_x': expected a finite number, got \"" + text +
              "\" (NaN and Inf are not readings; leave the cell empty for no reading)");
  }
  CHECK(refusal(folder, "log.csv", "t,steer,gps_x\n0,1e999,2\n") ==
        f + ":2:2: column 'steer': expected a finite number, got \"1e999\" (beyond the range of a double)");
  CHECK(refusal(folder, "log.csv", "t,steer,gps_x\n0,-1e400,2\n") ==
        f + ":2:2: column 'steer': expected a finite number, got \"-1e400\" (beyond the range of a double)");
}

TEST_CASE("csv: refused: an empty cell where the column has no empty cells", "[csv]") {
  TempFolder folder;
  const std::string f = (folder.path / "log.csv").string();
  CHECK(refusal(folder, "log.csv", "t,steer,gps_x\n0,1,2\n1, ,2\n") ==
        f + ":3:2: column 'steer': expected a number (this column has no empty cells), got an empty cell");
  CHECK(refusal(folder, "log.csv", "t,steer,gps_x\n0,1,2\n,1,2\n") ==
        f + ":3:1: column 't': expected a time (a finite number of seconds), got an empty cell");
}

TEST_CASE("csv: refused: time going backwards, repeated or not finite", "[csv]") {
  TempFolder folder;
  const std::string f = (folder.path / "log.csv").string();
  CHECK(refusal(folder, "log.csv", "t,steer,gps_x\n0,1,2\n0.004,1,2\n0.002,1,2\n") ==
        f + ":4:1: column 't': expected a time after t = 0.004 s (line 3), got 0.002 (time goes backwards)");
  CHECK(refusal(folder, "log.csv", "t,steer,gps_x\n0,1,2\n0.004,1,2\n0.004,1,2\n") ==
        f + ":4:1: column 't': expected a time after t = 0.004 s (line 3), got 0.004 again (a repeated instant)");
  CHECK(refusal(folder, "log.csv", "steer,gps_x,t\n1,2,0\n1,2,inf\n") ==
        f + ":3:3: column 't': expected a finite number, got \"inf\" (NaN and Inf are not readings)");
}

TEST_CASE("csv: refused: an empty line between rows, and a header without rows", "[csv]") {
  TempFolder folder;
  const std::string f = (folder.path / "log.csv").string();
  CHECK(refusal(folder, "log.csv", "t,steer,gps_x\n0,1,2\n\n1,1,2\n") ==
        f + ":3: expected a row of 3 cells, got an empty line (empty lines are allowed only at the end of the file)");
  CHECK(refusal(folder, "log.csv", "t,steer,gps_x\r\n\r\n") ==
        f + ": expected at least one row of data after the header (line 1), got none");
}

TEST_CASE("csv: refused: a line, a header, rows or cells beyond the limits", "[csv]") {
  TempFolder folder;
  const std::string f = (folder.path / "log.csv").string();
  CsvSchema schema = logSchema();
  schema.limits.maxLineBytes = 16;
  // 16 bytes are accepted, with a CR beyond them; 17 are not.
  const std::string row16 = "0.25,1.12345,2.5";
  REQUIRE(row16.size() == 16);
  const fs::path ok = folder.write("ok.csv", "t,steer,gps_x\n" + row16 + "\r\n");
  CHECK(mbobs::readCsvTable(ok, schema).rows() == 1);
  CHECK(refusal(folder, "log.csv", "t,steer,gps_x\n" + row16 + "7\n", schema) ==
        f + ":2: expected a line of at most 16 bytes, got a longer one (is this a CSV table?)");
  // A binary file with no line end at all stops at the limit.
  CHECK(refusal(folder, "log.csv", std::string(100000, '\0'), logSchema()) ==
        f + ":1: expected a line of at most 65536 bytes, got a longer one (is this a CSV table?)");

  schema = logSchema();
  schema.limits.maxColumns = 3;
  CHECK(refusal(folder, "log.csv", "t,steer,gps_x,wheel\n0,1,2,3\n", schema) ==
        f + ":1: expected at most 3 columns, got 4");
  schema = logSchema();
  schema.limits.maxRows = 2;
  CHECK(refusal(folder, "log.csv", "t,steer,gps_x\n0,1,2\n1,1,2\n2,1,2\n", schema) ==
        f + ":4: expected at most 2 rows (the limit of a table), got more");
  schema = logSchema();
  schema.limits.maxCells = 7;
  CHECK(refusal(folder, "log.csv", "t,steer,gps_x\n0,1,2\n1,1,2\n2,1,2\n", schema) ==
        f + ":4: expected at most 7 cells (the limit of a table), got more at row 3");
}

TEST_CASE("csv: refused: a binary file", "[csv]") {
  TempFolder folder;
  const std::string f = (folder.path / "log.csv").string();
  CHECK(refusal(folder, "log.csv", std::string("\x7f" "ELF\x02\x01\x01\0\0\0,x\n", 13)) ==
        f + ":1:1: expected a column name (printable text), got \"\\x7fELF\\x02\\x01\\x01\\x00\\x00\\x00\" (is this a CSV table?)");
}

TEST_CASE("csv: refused: a log shorter than the experiment, or starting after it", "[csv]") {
  TempFolder folder;
  const fs::path file = folder.write("log.csv", "t,steer,gps_x\n0.5,1,2\n1,1,2\n1.996,1,\n");
  const CsvTable table = mbobs::readCsvTable(file, logSchema());
  CHECK_NOTHROW(mbobs::requireCoverage(table, 0.5, 1.996));
  CHECK_NOTHROW(mbobs::requireCoverage(table, 0.5, 2.0, 0.004));
  CHECK(rejection([&] { mbobs::requireCoverage(table, 0.5, 2.0); }) ==
        file.string() + ": the log ends at t = 1.996 s (line 4), before the experiment does: expected rows up to "
                        "t = 2 s (the log is shorter than the experiment)");
  CHECK(rejection([&] { mbobs::requireCoverage(table, 0.0, 1.0); }) ==
        file.string() + ": the log starts at t = 0.5 s (line 2), after the experiment does: expected a row at t = 0 s or before");
  CHECK(rejection([&] { mbobs::requireCoverage(table, 1.0, 0.0); }) ==
        file.string() + ": expected an interval t0 <= t1 to cover, got [1, 0]");
}
