#include "mbobs/runner/recorded_log.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <set>

#include "mbobs/csv_table.hpp"
#include "mbobs/dynamics.hpp"
#include "mbobs/error.hpp"
#include "mbobs/estimation.hpp"
#include "mbobs/kinematics.hpp"
#include "mbobs/runner/grid.hpp"

namespace mbobs::runner {
namespace {

constexpr double kGridTolerance = 1e-9;  // s: how far a log time may be from k·Δt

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

ReplayLog readReplayLog(const StudyFactory& factory, const Model& truthModel, const Model& filterModel) {
  const Experiment& e = factory.experiment();
  const Eigen::Index steps = e.steps();
  // The columns: every channel of every sensor set, and the truth when it scores the run.
  std::vector<std::vector<std::string>> channelColumns;
  CsvSchema schema;
  schema.timeColumn = kLogTimeColumn;
  schema.timeMeaning = "time in s on the experiment's grid k*dt";
  schema.extraColumnsAllowed = true;  // inputs (read by the model), other sets' channels, notes
  std::set<std::string> named;
  for (std::size_t s = 0; s < e.sensorSets.size(); ++s) {
    const auto sensors = factory.sensors(filterModel, static_cast<int>(s), StudyFactory::Side::filter);
    channelColumns.push_back(factory.logColumns(sensors, static_cast<int>(s)));
    for (const auto& column : channelColumns.back())
      if (named.insert(column).second)
        schema.require(column, CsvCells::numbersOrEmpty,
                       "a channel of sensor set '" + e.sensorSets[s].name + "' (empty cell: no reading)");
  }
  const auto names = truthModel.coordinateNames();
  const auto& dofs = truthModel.independentIndices();
  const int n = truthModel.coordinateCount();
  if (e.log.truth) {
    std::set<int> dofSet(dofs.begin(), dofs.end());
    for (int c = 0; c < n; ++c)
      for (int kind = 0; kind < 3; ++kind) {
        const std::string column = truthColumn(names[static_cast<std::size_t>(c)], kind);
        if (!named.insert(column).second) continue;
        if (dofSet.count(c))
          schema.require(column, CsvCells::numbers, "the truth of a DOF (the log's \"truth\": true scores the run)");
        else
          schema.allow(column, CsvCells::numbersOrEmpty);
      }
  }
  const CsvTable table = readCsvTable(e.log.file, schema);
  requireCoverage(table, e.dt, static_cast<double>(steps) * e.dt, kGridTolerance);

  ReplayLog out;
  out.hasTruth = e.log.truth;
  out.readings.resize(e.sensorSets.size());
  std::vector<std::vector<std::size_t>> channelIndex(e.sensorSets.size());
  for (std::size_t s = 0; s < e.sensorSets.size(); ++s) {
    out.readings[s].assign(static_cast<std::size_t>(steps),
                           Measurement(static_cast<Eigen::Index>(channelColumns[s].size())));
    for (const auto& column : channelColumns[s]) channelIndex[s].push_back(table.column(column));
  }
  std::vector<std::array<long, 3>> truthIndex(static_cast<std::size_t>(n), {-1, -1, -1});
  if (out.hasTruth) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    out.truth.q = Eigen::MatrixXd::Constant(steps + 1, n, nan);
    out.truth.qp = out.truth.q;
    out.truth.qpp = out.truth.q;
    out.truth.t.resize(static_cast<std::size_t>(steps + 1));
    for (Eigen::Index i = 0; i <= steps; ++i) out.truth.t[static_cast<std::size_t>(i)] = static_cast<double>(i) * e.dt;
    for (int c = 0; c < n; ++c)
      for (int kind = 0; kind < 3; ++kind) {
        const std::string column = truthColumn(names[static_cast<std::size_t>(c)], kind);
        if (table.has(column)) truthIndex[static_cast<std::size_t>(c)][static_cast<std::size_t>(kind)] =
            static_cast<long>(table.column(column));
      }
  }
  std::vector<bool> seen(static_cast<std::size_t>(steps + 1), false);
  const std::size_t timeField = table.timeColumn() + 1;
  for (std::size_t row = 0; row < table.rows(); ++row) {
    const double t = table.time(row);
    const double k = std::round(t / e.dt);
    if (!(std::abs(t - k * e.dt) <= kGridTolerance))
      throw InputError(table.file() + ":" + std::to_string(table.line(row)) + ":" + std::to_string(timeField) +
                       ": column '" + kLogTimeColumn + "': expected a time on the experiment's grid k*dt (dt = " +
                       text(e.dt) + " s, within 1e-9 s), got " + text(t));
    if (k < 0.0 || k > static_cast<double>(steps)) continue;  // before the start or after the end
    const auto i = static_cast<Eigen::Index>(k);
    seen[static_cast<std::size_t>(i)] = true;
    if (i >= 1)
      for (std::size_t s = 0; s < e.sensorSets.size(); ++s) {
        Measurement& m = out.readings[s][static_cast<std::size_t>(i - 1)];
        for (std::size_t c = 0; c < channelIndex[s].size(); ++c) {
          const auto value = table.reading(row, channelIndex[s][c]);
          if (!value) continue;
          m.values[static_cast<Eigen::Index>(c)] = *value;
          m.available[static_cast<Eigen::Index>(c)] = true;
        }
      }
    if (out.hasTruth)
      for (int c = 0; c < n; ++c)
        for (int kind = 0; kind < 3; ++kind) {
          const long column = truthIndex[static_cast<std::size_t>(c)][static_cast<std::size_t>(kind)];
          if (column < 0) continue;
          const auto value = table.reading(row, static_cast<std::size_t>(column));
          if (!value) continue;
          auto& target = kind == 0 ? out.truth.q : kind == 1 ? out.truth.qp : out.truth.qpp;
          target(i, c) = *value;
        }
  }
  if (out.hasTruth) {
    for (Eigen::Index i = 1; i <= steps; ++i)
      if (!seen[static_cast<std::size_t>(i)])
        throw InputError(table.file() + ": no row at t = " + text(static_cast<double>(i) * e.dt) + " s (step " +
                         std::to_string(i) + "): a log with \"truth\": true needs a row at every step of dt = " +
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
  // The truth exactly as simulateGroundTruth makes it.
  GroundTruth groundTruth;
  groundTruth.dt = e.dt;
  {
    Kinematics kinematics(*truth);
    const State initial = initialState(*truth, kinematics);
    auto stepper = makeGroundTruthStepper(*truth, e.truthFormulation);
    groundTruth.truth = simulate(*truth, *stepper, initial, e.duration, e.dt);
  }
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
