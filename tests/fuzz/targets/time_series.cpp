// Fuzz target: the time-series reader of model inputs (mbobs::TimeSeries::fromText) with the
// object form of a foreign log: time column "time", origin 1.5 s, channels "a" (column "a"), "b"
// (column "x") and "c" (null: no column), with the default and with small limits.
#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "fuzz_targets.hpp"
#include "mbobs/time_series.hpp"

namespace mbobs_fuzz {
namespace {

const std::string kSeriesFile = "fuzz-log.csv";
constexpr double kOrigin = 1.5;

void requireSeries(bool condition, const std::string& what) {
  if (!condition) throw Finding("time series: " + what);
}

mbobs::TimeSeriesSource source() {
  const nlohmann::json spec = {{"file", kSeriesFile},
                               {"time_column", "time"},
                               {"time_origin_s", kOrigin},
                               {"columns", {{"b", "x"}, {"c", nullptr}}}};
  return mbobs::TimeSeriesSource::fromJson(spec, "fuzz", {"a", "b", "c"});
}

std::optional<mbobs::TimeSeries> readSeries(std::string_view input, const mbobs::CsvLimits& limits) {
  try {
    return mbobs::TimeSeries::fromText(std::string(input), kSeriesFile, source(), "input", limits);
  } catch (const mbobs::InputError& e) {
    const std::string message = e.what();
    requireSeries(message.rfind(kSeriesFile + ":", 0) == 0, "a refusal that does not start with the file: " + message);
    requireSeries(isOneLine(message), "a refusal of more than one line or with a control byte: " + message);
    requireSeries(message.size() < 4096, "a refusal of " + std::to_string(message.size()) + " bytes");
    return std::nullopt;
  }
}

// Between two rows a value lies between theirs; at a row it is the row's; outside it is held.
void check(const mbobs::TimeSeries& s) {
  const std::size_t rows = s.rows();
  requireSeries(rows >= 1, "a series without rows");
  requireSeries(s.mapped(0) && s.mapped(1) && !s.mapped(2), "the mapping is not the source's");
  for (std::size_t r = 0; r < rows; ++r) {
    requireSeries(std::isfinite(s.time(r)), "a time that is not finite");
    if (r > 0) requireSeries(s.time(r) > s.time(r - 1), "model times that do not increase");
    for (std::size_t c = 0; c < 2; ++c) {
      requireSeries(std::isfinite(s.sample(c, r)), "a sample that is not finite");
      requireSeries(s.value(c, s.time(r)) == s.sample(c, r), "the value at a row's time is not the row's");
      requireSeries(std::isfinite(s.slope(c, s.time(r))), "a slope that is not finite");
    }
    requireSeries(s.value(2, s.time(r)) == 0.0 && s.slope(2, s.time(r)) == 0.0, "an unmapped channel that is not 0");
    if (r + 1 < rows) {
      const double middle = s.time(r) + 0.5 * (s.time(r + 1) - s.time(r));
      for (std::size_t c = 0; c < 2; ++c) {
        const double lo = std::min(s.sample(c, r), s.sample(c, r + 1)), hi = std::max(s.sample(c, r), s.sample(c, r + 1));
        const double v = s.value(c, middle), margin = 1e-12 * std::max(std::abs(lo), std::abs(hi));
        requireSeries(v >= lo - margin && v <= hi + margin, "an interpolated value outside its segment");
      }
    }
  }
  for (std::size_t c = 0; c < 2; ++c) {
    requireSeries(s.value(c, s.startTime() - 1.0) == s.sample(c, 0) || !(s.startTime() - 1.0 < s.startTime()),
                  "the first value is not held before the table");
    requireSeries(s.value(c, s.endTime() + 1.0) == s.sample(c, rows - 1) || !(s.endTime() + 1.0 > s.endTime()),
                  "the last value is not held after the table");
    requireSeries(s.slope(c, s.endTime() + 1.0) == 0.0, "a slope after the table");
  }
}

bool same(const mbobs::TimeSeries& x, const mbobs::TimeSeries& y) {
  if (x.rows() != y.rows()) return false;
  for (std::size_t r = 0; r < x.rows(); ++r)
    if (x.time(r) != y.time(r) || x.sample(0, r) != y.sample(0, r) || x.sample(1, r) != y.sample(1, r)) return false;
  return true;
}

}  // namespace

Outcome timeSeries(std::string_view input) {
  const auto wide = readSeries(input, {});
  const auto small = readSeries(input, {64, 8, 50, 200});
  if (wide) check(*wide);
  if (small) check(*small);
  // Raising the limits never refuses more, nor reads differently.
  if (small) requireSeries(wide && same(*small, *wide), "higher limits changed the series");
  return wide ? Outcome::accepted : Outcome::rejected;
}

}  // namespace mbobs_fuzz
