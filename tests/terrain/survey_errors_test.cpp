// Reading a survey: what is accepted, and every malformed file refused with "file:line:".
#include <catch2/catch.hpp>

#include "mbobs/error.hpp"
#include "mesh_terrain.hpp"
#include "terrain/helpers.hpp"

using mbobs::vehicle::MeshTerrain;
using mbobs::vehicle::readSurvey;

namespace {

// Builds a mesh from `text` written to "<name>"; returns the InputError's message.
std::string refusal(const std::string& text, const std::string& name = "survey.csv") {
  terrain_test::TempDir dir;
  const auto file = dir.write(name, text);
  try {
    MeshTerrain::fromSurvey(file);
  } catch (const mbobs::InputError& error) {
    return error.what();
  }
  return "";
}

}  // namespace

TEST_CASE("a survey file is read with its columns in any order", "[terrain][survey]") {
  terrain_test::TempDir dir;
  const auto file = dir.write("s.csv",
                              "\xEF\xBB\xBF# total station export\r\n"
                              " z_m , x_m,y_m\r\n"
                              "\r\n"
                              "1.5, 0, 0\r\n"
                              "+2.5,10,0\r\n"
                              "# a comment between rows\r\n"
                              "3.5e0,0,1e1\r\n");
  const auto survey = readSurvey(file);
  REQUIRE(survey.points.size() == 3);
  CHECK(survey.points[0].x == 0.0);
  CHECK(survey.points[0].z == 1.5);
  CHECK(survey.points[1].x == 10.0);
  CHECK(survey.points[1].z == 2.5);
  CHECK(survey.points[2].y == 10.0);
  CHECK(survey.points[2].z == 3.5);
  CHECK(survey.points[0].line == 4);
  CHECK(survey.points[1].line == 5);
  CHECK(survey.points[2].line == 7);
  CHECK(survey.lastLine == 7);
  const MeshTerrain mesh(survey);
  CHECK(mesh.triangleCount() == 1);
}

TEST_CASE("every malformed survey is refused naming the file and the line", "[terrain][survey]") {
  using Catch::Contains;
  const std::string ok = "0,0,0\n10,0,0\n0,10,0\n";
  struct Case {
    const char* what;
    std::string text;
    const char* where;  // "survey.csv:<line>:"
    const char* detail;
  };
  const std::vector<Case> cases{
      {"missing column", "x_m,y_m\n0,0\n1,0\n0,1\n", "survey.csv:1:", "missing column 'z_m'"},
      {"unknown column", "x_m,y_m,z_m,code\n", "survey.csv:1:", "unknown column \"code\""},
      {"repeated column", "x_m,y_m,x_m\n", "survey.csv:1:", "appears twice"},
      {"misspelt column", "x,y_m,z_m\n" + ok, "survey.csv:1:", "unknown column \"x\""},
      {"too few cells", "x_m,y_m,z_m\n0,0,0\n10,0\n0,10,0\n", "survey.csv:3:", "expected 3 cells, got 2"},
      {"too many cells", "x_m,y_m,z_m\n0,0,0,4\n", "survey.csv:2:", "expected 3 cells, got 4"},
      {"not a number", "x_m,y_m,z_m\n0,0,0\n10,zero,0\n", "survey.csv:3:", "column y_m: expected a number (a coordinate in m), got \"zero\""},
      {"trailing garbage", "x_m,y_m,z_m\n0,0,0\n10,0,0m\n", "survey.csv:3:", "column z_m: expected a number (a coordinate in m), got \"0m\""},
      {"empty cell", "x_m,y_m,z_m\n0,0,0\n10,,0\n", "survey.csv:3:", "column y_m: expected a number (a coordinate in m), got an empty cell"},
      {"NaN", "x_m,y_m,z_m\n0,0,0\n# note\n10,0,nan\n", "survey.csv:4:", "column z_m: expected a finite number, got \"nan\" (NaN and Inf are not coordinates)"},
      {"Inf", "x_m,y_m,z_m\n0,0,0\n10,0,0\ninf,0,0\n", "survey.csv:4:", "column x_m: expected a finite number, got \"inf\""},
      {"-Inf", "x_m,y_m,z_m\n-inf,0,0\n", "survey.csv:2:", "column x_m: expected a finite number, got \"-inf\""},
      {"overflow", "x_m,y_m,z_m\n0,1e999,0\n", "survey.csv:2:", "column y_m: expected a finite number, got \"1e999\" (out of the range of a double)"},
      {"empty file", "", "survey.csv:1:", "empty survey"},
      {"header only", "x_m,y_m,z_m\n", "survey.csv:1:", "at least 3 points, got 0"},
      {"two points", "x_m,y_m,z_m\n0,0,0\n1,0,0\n\n", "survey.csv:4:", "at least 3 points, got 2"},
      {"duplicate (x, y)", "x_m,y_m,z_m\n0,0,0\n10,0,0\n0,10,0\n5,5,0\n10,0.0,0.2\n", "survey.csv:6:",
       "repeats the (x, y) of line 3"},
      {"collinear", "x_m,y_m,z_m\n0,0,0\n1,2,0\n2,4,1\n-3,-6,0\n10,20,5\n", "survey.csv:6:", "one line"},
  };
  for (const auto& c : cases) {
    INFO(c.what);
    const std::string message = refusal(c.text);
    CHECK_THAT(message, Contains(c.where) && Contains(c.detail));
  }
  CHECK_THAT(refusal("x_m,y_m,z_m\n" + ok, "other name.csv"), Catch::Equals(""));
}

TEST_CASE("a survey beyond the CSV reader's limits is refused at the limit", "[terrain][survey]") {
  // Each limit with a file just within it (read) and one just beyond (refused at that line).
  terrain_test::TempDir dir;
  const std::string header = "x_m,y_m,z_m\n";
  const std::string points = "0,0,0\n10,0,0\n0,10,0\n";
  auto read = [&](const std::string& text, const mbobs::CsvLimits& limits) {
    try {
      return std::to_string(readSurvey(dir.write("big.csv", text), limits).points.size()) + " points";
    } catch (const mbobs::InputError& error) {
      return std::string(error.what());
    }
  };
  const std::string big = (dir.path() / "big.csv").string();
  mbobs::CsvLimits limits;
  SECTION("line length") {
    limits.maxLineBytes = 12;
    CHECK(read(header + points + "1,1,00000.5\n", limits) == "4 points");  // 11 bytes
    CHECK(read(header + points + "1,1,000000.5\r\n", limits) == "4 points");  // 12 bytes and CR
    CHECK(read(header + points + "1,1,0000000.5\n", limits) ==
          big + ":5: expected a line of at most 12 bytes, got a longer one (is this a CSV table?)");
    // Comment lines count too: the file is bounded, not only its rows.
    CHECK(read(header + "# " + std::string(20, '-') + "\n" + points, limits) ==
          big + ":2: expected a line of at most 12 bytes, got a longer one (is this a CSV table?)");
  }
  SECTION("cells of the header") {
    limits.maxColumns = 3;
    CHECK(read(header + points, limits) == "3 points");
    CHECK(read("# export\nx_m,y_m,z_m,code\n" + points, limits) == big + ":2: expected at most 3 columns, got 4");
  }
  SECTION("rows") {
    limits.maxRows = 3;
    CHECK(read(header + points, limits) == "3 points");
    CHECK(read(header + points + "# last\n5,5,1\n", limits) ==
          big + ":6: expected at most 3 rows (the limit of a table), got more");
  }
  SECTION("cells") {
    limits.maxCells = 10;  // 3 rows of 3 cells
    CHECK(read(header + points, limits) == "3 points");
    CHECK(read(header + points + "5,5,1\n", limits) ==
          big + ":5: expected at most 10 cells (the limit of a table), got more at row 4");
  }
  SECTION("the defaults are the CSV reader's") {
    CHECK(read(header + points + "1,1," + std::string(65536, '0') + "\n", limits) ==
          big + ":5: expected a line of at most 65536 bytes, got a longer one (is this a CSV table?)");
  }
}

TEST_CASE("a missing survey file is refused naming it", "[terrain][survey]") {
  try {
    MeshTerrain::fromSurvey("/nonexistent/folder/s.csv");
    FAIL("no error");
  } catch (const mbobs::InputError& error) {
    CHECK_THAT(error.what(), Catch::Contains("/nonexistent/folder/s.csv"));
  }
}

TEST_CASE("points too close to triangulate are refused and close ones are kept", "[terrain][survey]") {
  // Two points 1e-13 m apart (distinct, so not an exact duplicate) in a 10 m survey.
  const std::string corners = "x_m,y_m,z_m\n0,0,0\n10,0,0\n10,10,0\n0,10,0\n";
  CHECK_THAT(refusal(corners + "5,5,0\n5.0000000000001,5,1\n"),
             Catch::Contains("survey.csv:7:") && Catch::Contains("from line 6") && Catch::Contains("too close"));
  // 1 µm apart: two vertices, each with its own height.
  terrain_test::TempDir dir;
  const MeshTerrain mesh(readSurvey(dir.write("close.csv", corners + "5,5,0\n5.000001,5,1\n")));
  CHECK(mesh.triangleCount() == 2 * 6 - 2 - 4);
  double z = 0.0;
  Eigen::Vector3d n;
  mesh.query(5.0, 5.0, z, n);
  CHECK(z == 0.0);
  mesh.query(5.000001, 5.0, z, n);
  CHECK(z == 1.0);
}
