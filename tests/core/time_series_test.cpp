// Input time series from a CSV file (core/include/mbobs/time_series.hpp): linear interpolation
// and its slope against hand values, the held ends, the time origin, the mapping of channels to
// a foreign log's columns (other columns ignored even if empty), unmapped channels at 0, the JSON
// form read strictly and written back resolved, and every refusal with its message.
#include <functional>
#include <string>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "mbobs/error.hpp"
#include "mbobs/time_series.hpp"

namespace {

using mbobs::TimeSeries;
using mbobs::TimeSeriesSource;
using nlohmann::json;

const std::vector<std::string> kChannels = {"steering_rad", "accel_m_s2"};

std::string seriesErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const mbobs::InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

TimeSeries readText(const std::string& text, const TimeSeriesSource& source) {
  return TimeSeries::fromText(text, "log.csv", source, "input");
}

TimeSeriesSource sourceOf(const json& j) { return TimeSeriesSource::fromJson(j, "p/maneuver", kChannels); }

}  // namespace

TEST_CASE("time series: linear interpolation, right-hand slope at a row, held ends", "[core][time_series]") {
  const TimeSeries s = readText("t_s,steering_rad,accel_m_s2\n1,0.1,2\n2,0.3,-2\n4,0.3,0\n", sourceOf("log.csv"));
  CHECK(s.rows() == 3);
  CHECK(s.startTime() == 1.0);
  CHECK(s.endTime() == 4.0);
  CHECK(s.value(0, 1.5) == Approx(0.2).epsilon(1e-15));
  CHECK(s.slope(0, 1.5) == Approx(0.2).epsilon(1e-15));
  CHECK(s.value(1, 1.25) == Approx(1.0).epsilon(1e-15));
  CHECK(s.slope(1, 1.25) == Approx(-4.0).epsilon(1e-15));
  // At a row: its value, and the slope of the segment that starts there.
  CHECK(s.value(0, 2.0) == 0.3);
  CHECK(s.slope(0, 2.0) == 0.0);
  CHECK(s.slope(1, 2.0) == Approx(1.0).epsilon(1e-15));
  CHECK(s.value(1, 1.0) == 2.0);
  CHECK(s.slope(1, 1.0) == Approx(-4.0).epsilon(1e-15));
  // Outside: the end values, slope 0.
  CHECK(s.value(0, 0.0) == 0.1);
  CHECK(s.slope(0, 0.0) == 0.0);
  CHECK(s.value(1, 9.0) == 0.0);
  CHECK(s.value(0, 4.0) == 0.3);
  CHECK(s.slope(1, 4.0) == 0.0);
  // No file: every channel 0.
  const TimeSeries none(kChannels);
  CHECK(none.empty());
  CHECK(none.value(1, 3.0) == 0.0);
  CHECK(none.slope(0, 3.0) == 0.0);
}

TEST_CASE("time series: the origin, the column mapping and null channels", "[core][time_series]") {
  // A foreign log: its own column names, a clock starting at 149.99 s, columns not read left
  // empty, an empty cell in a column nobody reads.
  const std::string log =
      "time,ax,steer,vy,note\n"
      "149.99,1.5,0.01,0.2,\n"
      "150.0,2.5,0.03,,x\n"
      "150.01,2.5,0.02,,\n";
  const TimeSeriesSource source = sourceOf(
      {{"file", "log.csv"}, {"time_column", "time"}, {"time_origin_s", 149.99},
       {"columns", {{"steering_rad", "steer"}, {"accel_m_s2", "ax"}}}});
  const TimeSeries s = readText(log, source);
  CHECK(s.startTime() == 0.0);
  CHECK(s.time(1) == Approx(0.01).margin(1e-12));
  CHECK(s.value(0, 0.005) == Approx(0.02).margin(1e-12));
  CHECK(s.slope(0, 0.005) == Approx(2.0).epsilon(1e-9));
  CHECK(s.value(1, 0.005) == Approx(2.0).margin(1e-12));
  CHECK(s.value(0, 0.015) == Approx(0.025).margin(1e-12));
  CHECK(s.column(0) == "steer");
  // A channel mapped to null is 0 and reads no column: the log needs none for it.
  const TimeSeries noAccel = readText("time,steer\n149.99,0.01\n150,0.03\n",
                                      sourceOf({{"file", "log.csv"}, {"time_column", "time"},
                                                {"time_origin_s", 149.99},
                                                {"columns", {{"steering_rad", "steer"}, {"accel_m_s2", nullptr}}}}));
  CHECK_FALSE(noAccel.mapped(1));
  CHECK(noAccel.mapped(0));
  CHECK(noAccel.value(1, 0.005) == 0.0);
  CHECK(noAccel.slope(1, 0.005) == 0.0);
  CHECK(noAccel.sample(1, 0) == 0.0);
  CHECK(noAccel.value(0, 0.005) == Approx(0.02).margin(1e-12));
  // Not listed in "columns": read under its own name.
  const TimeSeries own = readText("t_s,steer,accel_m_s2\n0,1,7\n1,2,9\n",
                                  sourceOf({{"file", "x.csv"}, {"columns", {{"steering_rad", "steer"}}}}));
  CHECK(own.value(1, 0.5) == 8.0);
  CHECK(own.value(0, 0.5) == 1.5);
}

TEST_CASE("time series: the JSON form, read strictly and written back resolved", "[core][time_series]") {
  CHECK(sourceOf("drive.csv").toJson() == json("drive.csv"));
  const TimeSeriesSource mapped = sourceOf({{"file", "drive.csv"}, {"time_origin_s", 149.99},
                                            {"columns", {{"accel_m_s2", nullptr}}}});
  CHECK(mapped.toJson() == json({{"file", "drive.csv"},
                                 {"columns", {{"steering_rad", "steering_rad"}, {"accel_m_s2", nullptr}}},
                                 {"time_column", "t_s"},
                                 {"time_origin_s", 149.99}}));
  CHECK(sourceOf(mapped.toJson()).toJson() == mapped.toJson());
  auto error = [](const json& j) { return seriesErrorOf([&] { sourceOf(j); }); };
  CHECK(error("") == "p/maneuver: expected a file name, got \"\"");
  CHECK(error(3) == "p/maneuver: expected a file name or an object {\"file\": ..., \"columns\": {...}, "
                    "\"time_origin_s\": ...}, got 3");
  CHECK(error({{"columns", json::object()}}) == "p/maneuver/file: missing required key (the CSV file)");
  CHECK(error({{"file", ""}}) == "p/maneuver/file: expected a file name, got \"\"");
  CHECK(error({{"file", "a.csv"}, {"time_orign_s", 1}}) ==
        "p/maneuver: unknown key 'time_orign_s'; did you mean 'time_origin_s'? (valid keys: columns, file, "
        "time_column, time_origin_s)");
  CHECK(error({{"file", "a.csv"}, {"time_origin_s", "soon"}}) ==
        "p/maneuver/time_origin_s: expected a number, got string \"soon\"");
  CHECK(error({{"file", "a.csv"}, {"time_column", ""}}) == "p/maneuver/time_column: expected a column name, got \"\"");
  CHECK(error({{"file", "a.csv"}, {"columns", {{"steer_rad", "steer"}}}}) ==
        "p/maneuver/columns: unknown key 'steer_rad'; did you mean 'steering_rad'? (valid keys: accel_m_s2, "
        "steering_rad)");
  CHECK(error({{"file", "a.csv"}, {"columns", {{"steering_rad", 2}}}}) ==
        "p/maneuver/columns/steering_rad: expected a column name or null (no such signal: 0), got 2");
  CHECK(error({{"file", "a.csv"}, {"columns", {{"steering_rad", ""}}}}) ==
        "p/maneuver/columns/steering_rad: expected a column name or null (no such signal: 0), got \"\"");
  CHECK(error({{"file", "a.csv"}, {"columns", {"steer"}}}) ==
        "p/maneuver/columns: expected an object {CHANNEL: COLUMN or null}, got [\"steer\"]");
}

TEST_CASE("time series: refusals name the file, the line and the column", "[core][time_series]") {
  const TimeSeriesSource source = sourceOf({{"file", "log.csv"}, {"columns", {{"steering_rad", "steer"}}}});
  auto error = [&](const std::string& text) { return seriesErrorOf([&] { readText(text, source); }); };
  CHECK(error("") == "log.csv: empty input file (expected the header 't_s,steer,accel_m_s2')");
  CHECK(error("t_s,steer,accel_m_s2\n") == "log.csv: the input has a header but no rows");
  CHECK(error("t_s,ax\n0,0\n") ==
        "log.csv:1: expected a header with the columns t_s,steer,accel_m_s2 (any order, other columns allowed); "
        "missing 'steer', 'accel_m_s2' in \"t_s,ax\"");
  CHECK(error("t_s,steer,accel_m_s2,steer\n0,0,0,0\n") == "log.csv:1: column 'steer' appears twice in the header");
  CHECK(error("t_s,steer,accel_m_s2\n0,0,0\n1,0\n") == "log.csv:3: expected 3 cells as in the header, got 2");
  CHECK(error("t_s,steer,accel_m_s2\n0,zero,0\n") == "log.csv:2: column steer: expected a finite number, got \"zero\"");
  CHECK(error("t_s,steer,accel_m_s2\n0,0,\n") == "log.csv:2: column accel_m_s2: expected a finite number, got \"\"");
  CHECK(error("t_s,steer,accel_m_s2\n0,0,inf\n") == "log.csv:2: column accel_m_s2: expected a finite number, got \"inf\"");
  CHECK(error("t_s,steer,accel_m_s2\n0,0,0\n0,0,0\n") ==
        "log.csv:3: column t_s: expected a time after t = 0 s (line 2), got 0 again (a repeated instant)");
  CHECK(error("t_s,steer,accel_m_s2\n150,0,0\n149.99,0,0\n") ==
        "log.csv:3: column t_s: expected a time after t = 150 s (line 2), got 149.99 (time goes backwards)");
  CHECK(error("t_s,steer,accel_m_s2\n0,0,0\n\n1,0,0\n") == "log.csv:3: blank line inside the table");
  // Finite cells whose interpolation would overflow: a change beyond the range of a double, rows
  // too close for their change, times the origin makes equal or infinite.
  CHECK(error("t_s,steer,accel_m_s2\n0,1.7e308,0\n1,-1.7e308,0\n") ==
        "log.csv:3: column steer: a change from 1.7e+308 (line 2) to -1.7e+308 in 1 s, a rate beyond the range of a double");
  CHECK(error("t_s,steer,accel_m_s2\n0,0,0\n1e-300,0,1e10\n") ==
        "log.csv:3: column accel_m_s2: a change from 0 (line 2) to 1e+10 in 1e-300 s, a rate beyond the range of a "
        "double");
  const TimeSeriesSource late = sourceOf({{"file", "log.csv"}, {"time_origin_s", 1.5}, {"columns", {{"steering_rad", "steer"}}}});
  CHECK(seriesErrorOf([&] { readText("t_s,steer,accel_m_s2\n1.5,0,0\n1.5000000000000002,0,0\n1.5000000000000004,0,0\n", late); }) ==
        "(no InputError)");
  const TimeSeriesSource far = sourceOf({{"file", "log.csv"}, {"time_origin_s", -1.7e308}, {"columns", {{"steering_rad", "steer"}}}});
  CHECK(seriesErrorOf([&] { readText("t_s,steer,accel_m_s2\n1.7e308,0,0\n", far); }) ==
        "log.csv:2: column t_s: expected a time that stays finite once the time origin -1.7e+308 s is subtracted, got 1.7e+308");
  const TimeSeriesSource big = sourceOf({{"file", "log.csv"}, {"time_origin_s", 1e17}, {"columns", {{"steering_rad", "steer"}}}});
  CHECK(seriesErrorOf([&] { readText("t_s,steer,accel_m_s2\n0,0,0\n1,0,0\n", big); }) ==
        "log.csv:3: column t_s: expected a time after the previous row's (line 2) once the time origin 1e+17 s "
        "is subtracted, got 1 (0 s after it)");
  CHECK(seriesErrorOf([&] { TimeSeries::fromFile(source, "/nonexistent", "input"); }) ==
        "/nonexistent/log.csv: cannot open the input file");
  // The size limits are the CSV reader's.
  mbobs::CsvLimits limits;
  limits.maxRows = 1;
  CHECK(seriesErrorOf([&] {
          TimeSeries::fromText("t_s,steer,accel_m_s2\n0,0,0\n1,0,0\n", "log.csv", source, "input", limits);
        }) == "log.csv:3: expected at most 1 rows (the limit of a table), got more");
}
