#pragma once
/// Reading a point survey: a CSV file with the header `x_m,y_m,z_m` (the three columns in
/// any order, no others) and one surveyed ground point per row, coordinates in metres in
/// the terrain frame (x east/forward, y north/left, z up). Blank lines and lines starting
/// with '#' are skipped; cells may be padded with spaces; a UTF-8 byte-order mark and CRLF
/// line ends are accepted.
#include <filesystem>
#include <string>
#include <vector>

#include "mbobs/csv_table.hpp"

namespace mbobs::vehicle {

/// One surveyed point and the line of the file it came from (1-based; 0 if not from a file).
struct SurveyPoint {
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
  int line = 0;
};

/// The points of a survey and where they came from, for error messages.
struct Survey {
  std::vector<SurveyPoint> points;
  std::string source;  ///< the file name as given, or a description ("points")
  int lastLine = 0;    ///< the number of lines of the file, named by errors about the whole file
};

/// Reads a survey file, line by line, within `limits` (the CSV reader's: line length, cells of
/// the header, rows, rows × cells; docs/errors.md "Terrain surveys"). Throws InputError
/// "file:line: ..." for an unreadable file, a missing, repeated or unknown column, a row with
/// the wrong number of cells, a cell that is not a number or is NaN/Inf, a limit exceeded.
/// Checks of the point set (at least 3 points, no repeated (x, y), not all on one line) are
/// made by MeshTerrain, which names the lines too.
Survey readSurvey(const std::filesystem::path& file, const CsvLimits& limits = {});

}  // namespace mbobs::vehicle
