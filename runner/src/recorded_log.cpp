#include "mbobs/runner/recorded_log.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <set>

#include "mbobs/csv_table.hpp"
#include "mbobs/error.hpp"
#include "mbobs/estimation.hpp"
#include "mbobs/runner/grid.hpp"

namespace mbobs::runner {
namespace {

constexpr double kGridTolerance = 1e-9;  // s: how far a log time may be from k·Δt
/// The column index of a channel the log does not record ("log_columns" null).
constexpr std::size_t kNoColumn = static_cast<std::size_t>(-1);

/// 17 significant digits: the shortest precision that reads back as the same double.
void putNumber(std::string& line, double x) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", x);
  line += buffer;
}

/// The shortest text that reads back as x (for messages).
std::string text(double x) {
  char buffer[40];
  const auto end = std::to_chars(buffer, buffer + sizeof buffer, x).ptr;
  return std::string(buffer, end);
}

}  // namespace

std::string truthColumn(const std::string& coordinate, int kind) {
  std::string out = "true/";
  out += coordinate;
  out += kind == 0 ? "" : kind == 1 ? "/rate" : "/accel";
  return out;
}

namespace {

/// The log's columns an experiment reads: every channel of every sensor set, the DOFs' truth
/// (with "truth": true) and the outputs' measured truth ("output_truth").
struct LogLayout {
  CsvSchema schema;
  std::vector<std::vector<std::string>> channelColumns;  ///< per sensor set
};

LogLayout logLayout(const StudyFactory& factory, const Model& truthModel, const Model& filterModel) {
  const Experiment& e = factory.experiment();
  LogLayout out;
  out.schema.timeColumn = e.log.timeColumn;
  out.schema.timeMeaning = e.log.timeOrigin == 0.0 ? "time in s on the experiment's grid k*dt"
                                                   : "time in s on the grid time_origin_s + k*dt";
  out.schema.extraColumnsAllowed = true;  // inputs (read by the model), other sets' channels, notes
  std::set<std::string> named;
  for (std::size_t s = 0; s < e.sensorSets.size(); ++s) {
    const auto sensors = factory.sensors(filterModel, static_cast<int>(s), StudyFactory::Side::filter);
    out.channelColumns.push_back(factory.logColumns(sensors, static_cast<int>(s)));
    for (const auto& column : out.channelColumns.back())
      if (!column.empty() && named.insert(column).second)
        out.schema.require(column, CsvCells::numbersOrEmpty,
                           "a channel of sensor set '" + e.sensorSets[s].name + "' (empty cell: no reading)");
  }
  if (e.log.truth) {
    const auto names = truthModel.coordinateNames();
    const auto& dofs = truthModel.independentIndices();
    const std::set<int> dofSet(dofs.begin(), dofs.end());
    for (int c = 0; c < truthModel.coordinateCount(); ++c)
      for (int kind = 0; kind < 3; ++kind) {
        const std::string column = truthColumn(names[static_cast<std::size_t>(c)], kind);
        if (!named.insert(column).second) continue;
        if (dofSet.count(c))
          out.schema.require(column, CsvCells::numbers, "the truth of a DOF (the log's \"truth\": true scores the run)");
        else
          out.schema.allow(column, CsvCells::numbersOrEmpty);
      }
  }
  const auto outputs = filterModel.outputNames();
  for (const auto& [output, column] : e.log.outputTruth) {
    if (std::find(outputs.begin(), outputs.end(), output) == outputs.end()) {
      std::string list;
      for (const auto& name : outputs) list += (list.empty() ? "" : ", ") + name;
      throw InputError(e.file + ": " + e.log.path + "/output_truth/" + output + ": expected an output of model '" +
                       filterModel.name() + "' (" + (list.empty() ? "it has none" : list) + "), got \"" + output + "\"");
    }
    if (named.insert(column).second)
      out.schema.require(column, CsvCells::numbersOrEmpty,
                         "the measured truth of model output '" + output + "' (empty cell: none at that instant)");
  }
  return out;
}

/// The step of a row's time on the grid time_origin_s + k·Δt; InputError naming the cell if it
/// is off the grid.
double stepOf(const CsvTable& table, std::size_t row, const LogSource& log, double dt) {
  const double t = table.time(row) - log.timeOrigin;
  const double k = std::round(t / dt);
  if (!(std::abs(t - k * dt) <= kGridTolerance))
    throw InputError(table.file() + ":" + std::to_string(table.line(row)) + ":" +
                     std::to_string(table.timeColumn() + 1) + ": column '" + log.timeColumn +
                     "': expected a time on the experiment's grid " +
                     (log.timeOrigin == 0.0 ? std::string() : "time_origin_s + ") + "k*dt (" +
                     (log.timeOrigin == 0.0 ? std::string() : "time_origin_s = " + text(log.timeOrigin) + " s, ") +
                     "dt = " + text(dt) + " s, within 1e-9 s), got " + text(table.time(row)));
  return k;
}

/// Marks the readings of `row` (step i) in every sensor set; with "repeated_readings": "drop",
/// a value equal to the same column's value on the previous row is no reading.
void readChannels(const CsvTable& table, std::size_t row, Eigen::Index i, bool dropRepeats,
                  const std::vector<std::vector<std::size_t>>& channelIndex, ReplayLog& out) {
  for (std::size_t s = 0; s < channelIndex.size(); ++s) {
    Measurement& m = out.readings[s][static_cast<std::size_t>(i - 1)];
    for (std::size_t c = 0; c < channelIndex[s].size(); ++c) {
      if (channelIndex[s][c] == kNoColumn) continue;
      const auto value = table.reading(row, channelIndex[s][c]);
      if (!value) continue;
      if (dropRepeats && row > 0) {
        const auto previous = table.reading(row - 1, channelIndex[s][c]);
        if (previous && *previous == *value) continue;
      }
      m.values[static_cast<Eigen::Index>(c)] = *value;
      m.available[static_cast<Eigen::Index>(c)] = true;
    }
  }
}

/// Reads `columns[k]` of `row` into `target(i, k)` where the cell has a value (−1: no column).
void readTruthRow(const CsvTable& table, std::size_t row, Eigen::Index i, const std::vector<long>& columns,
                  Eigen::MatrixXd& target) {
  for (std::size_t k = 0; k < columns.size(); ++k) {
    if (columns[k] < 0) continue;
    const auto value = table.reading(row, static_cast<std::size_t>(columns[k]));
    if (value) target(i, static_cast<Eigen::Index>(k)) = *value;
  }
}

}  // namespace

ReplayLog readReplayLog(const StudyFactory& factory, const Model& truthModel, const Model& filterModel) {
  const Experiment& e = factory.experiment();
  const Eigen::Index steps = e.steps();
  const LogLayout layout = logLayout(factory, truthModel, filterModel);
  const CsvTable table = readCsvTable(e.log.file, layout.schema);
  requireCoverage(table, e.log.timeOrigin + e.dt, e.log.timeOrigin + static_cast<double>(steps) * e.dt,
                  kGridTolerance);

  ReplayLog out;
  out.hasTruth = e.log.truth;
  out.readings.resize(e.sensorSets.size());
  std::vector<std::vector<std::size_t>> channelIndex(e.sensorSets.size());
  for (std::size_t s = 0; s < e.sensorSets.size(); ++s) {
    out.readings[s].assign(static_cast<std::size_t>(steps),
                           Measurement(static_cast<Eigen::Index>(layout.channelColumns[s].size())));
    for (const auto& column : layout.channelColumns[s])
      channelIndex[s].push_back(column.empty() ? kNoColumn : table.column(column));
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto names = truthModel.coordinateNames();
  const int n = truthModel.coordinateCount();
  std::array<std::vector<long>, 3> truthIndex;  // per kind: the column of each coordinate
  std::array<Eigen::MatrixXd*, 3> truthTarget{&out.truth.q, &out.truth.qp, &out.truth.qpp};
  if (out.hasTruth) {
    for (int kind = 0; kind < 3; ++kind) {
      *truthTarget[static_cast<std::size_t>(kind)] = Eigen::MatrixXd::Constant(steps + 1, n, nan);
      for (int c = 0; c < n; ++c) {
        const std::string column = truthColumn(names[static_cast<std::size_t>(c)], kind);
        truthIndex[static_cast<std::size_t>(kind)].push_back(table.has(column) ? static_cast<long>(table.column(column)) : -1);
      }
    }
    out.truth.t.resize(static_cast<std::size_t>(steps + 1));
    for (Eigen::Index i = 0; i <= steps; ++i) out.truth.t[static_cast<std::size_t>(i)] = static_cast<double>(i) * e.dt;
  }
  std::vector<long> outputIndex;
  for (const auto& [output, column] : e.log.outputTruth) {
    out.outputTruthNames.push_back(output);
    outputIndex.push_back(static_cast<long>(table.column(column)));
  }
  out.outputTruth = Eigen::MatrixXd::Constant(steps + 1, static_cast<Eigen::Index>(outputIndex.size()), nan);

  std::vector<bool> seen(static_cast<std::size_t>(steps + 1), false);
  for (std::size_t row = 0; row < table.rows(); ++row) {
    const double k = stepOf(table, row, e.log, e.dt);
    if (k < 0.0 || k > static_cast<double>(steps)) continue;  // before the start or after the end
    const auto i = static_cast<Eigen::Index>(k);
    seen[static_cast<std::size_t>(i)] = true;
    if (i >= 1) readChannels(table, row, i, e.log.dropRepeatedReadings, channelIndex, out);
    if (out.hasTruth)
      for (std::size_t kind = 0; kind < 3; ++kind) readTruthRow(table, row, i, truthIndex[kind], *truthTarget[kind]);
    readTruthRow(table, row, i, outputIndex, out.outputTruth);
  }
  if (out.hasTruth) {
    for (Eigen::Index i = 1; i <= steps; ++i)
      if (!seen[static_cast<std::size_t>(i)])
        throw InputError(table.file() + ": no row at t = " + text(e.log.timeOrigin + static_cast<double>(i) * e.dt) +
                         " s (step " + std::to_string(i) + "): a log with \"truth\": true needs a row at every step of dt = " +
                         text(e.dt) + " s");
    const auto rows = Eigen::seqN(1, steps);
    out.fullTruth = out.truth.q(rows, Eigen::all).allFinite() && out.truth.qp(rows, Eigen::all).allFinite() &&
                    out.truth.qpp(rows, Eigen::all).allFinite();
  }
  return out;
}

std::string recordLogCsv(const StudyFactory& factory, int set, int repetition) {
  const Experiment& e = factory.experiment();
  const auto truth = factory.truthModel();
  GroundTruth groundTruth;
  groundTruth.dt = e.dt;
  groundTruth.truth = simulateAsGroundTruth(*truth, e.duration, e.dt, e.truthFormulation);
  const auto sensors = factory.sensors(*truth, set, StudyFactory::Side::truth);
  const auto columns = factory.logColumns(sensors, set);
  const auto readings = synthesizeMeasurements(sensors, groundTruth, repetitionSeed(e.seed, repetition));

  const auto names = truth->coordinateNames();
  const int n = truth->coordinateCount();
  // The model's inputs (the vehicle's maneuver), read back by the model from this log.
  const auto inputNames = truth->inputNames();
  Eigen::VectorXd input(static_cast<Eigen::Index>(inputNames.size()));
  std::set<std::string> taken{kLogTimeColumn};
  taken.insert(columns.begin(), columns.end());
  for (int c = 0; c < n; ++c)
    for (int kind = 0; kind < 3; ++kind) taken.insert(truthColumn(names[static_cast<std::size_t>(c)], kind));
  for (const auto& name : inputNames)
    if (name.empty() || name.find_first_of(",\"\r\n") != std::string::npos || !taken.insert(name).second)
      throw InputError("model '" + truth->name() + "': input name \"" + name +
                       "\" cannot be a log column: expected a non-empty name without ',', '\"' or line breaks "
                       "that no other column of the log has");
  std::string out = kLogTimeColumn;
  // Appended piece by piece: `"," + name` trips a GCC 12 -Wrestrict false positive in Release.
  for (const auto* group : {&inputNames, &columns})
    for (const auto& column : *group) {
      if (column.empty()) continue;  // a channel "log_columns" leaves out of the log
      out += ',';
      out += column;
    }
  for (int c = 0; c < n; ++c)
    for (int kind = 0; kind < 3; ++kind) {
      out += ',';
      out += truthColumn(names[static_cast<std::size_t>(c)], kind);
    }
  out += '\n';
  const auto& tr = groundTruth.truth;
  std::string line;
  for (std::size_t i = 0; i < tr.size(); ++i) {
    line.clear();
    putNumber(line, tr.t[i]);
    truth->inputs(tr.t[i], input);
    for (const double u : input) {
      line += ',';
      putNumber(line, u);
    }
    const Measurement* m = i == 0 ? nullptr : &readings[i - 1];
    for (std::size_t c = 0; c < columns.size(); ++c) {
      if (columns[c].empty()) continue;
      line += ',';
      if (m != nullptr && m->available[static_cast<Eigen::Index>(c)]) putNumber(line, m->values[static_cast<Eigen::Index>(c)]);
    }
    const auto row = static_cast<Eigen::Index>(i);
    for (int c = 0; c < n; ++c)
      for (const auto* matrix : {&tr.q, &tr.qp, &tr.qpp}) {
        line += ',';
        putNumber(line, (*matrix)(row, c));
      }
    out += line;
    out += '\n';
  }
  return out;
}

}  // namespace mbobs::runner
