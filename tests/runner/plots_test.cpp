// Text from an experiment reaches gnuplot scripts only through runner::gnuplotString: no name
// can end a line of the script and run a command of its own (docs/errors.md, "What mbobs
// trusts").
#include <cmath>
#include <cstdlib>
#include <fstream>

#include <catch2/catch.hpp>

#include "mbobs/runner/plots.hpp"
#include "support.hpp"

using namespace runner_test;
using nlohmann::json;

namespace {

/// What gnuplot prints for gnuplotString(text): each control byte as \xNN, ' as U+2019.
std::string shownAs(const std::string& text) {
  static const char hex[] = "0123456789abcdef";
  std::string out;
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte < 0x20 || byte == 0x7f) out += std::string("\\x") + hex[byte >> 4] + hex[byte & 15];
    else if (c == '\'') out += "\u2019";
    else out += c;
  }
  return out;
}

const char* kPayload = "system 'touch PWNED'";

}  // namespace

TEST_CASE("gnuplot strings: every control character is written visibly, never raw, and no quote", "[runner][plots]") {
  for (int byte = 0; byte < 256; ++byte) {
    const std::string text = std::string("a") + static_cast<char>(byte) + kPayload + static_cast<char>(byte) + "'b";
    const std::string literal = mbobs::runner::gnuplotString(text);
    INFO("byte " << byte);
    REQUIRE(literal.size() >= 2);
    CHECK(literal.front() == '\'');
    CHECK(literal.back() == '\'');
    for (const char c : literal) {
      const auto b = static_cast<unsigned char>(c);
      CHECK_FALSE((b < 0x20 || b == 0x7f));
    }
    // No quote inside that could end the string.
    const std::string inside = literal.substr(1, literal.size() - 2);
    CHECK(inside.find('\'') == std::string::npos);
    CHECK(inside == shownAs(text));
  }
}

TEST_CASE("gnuplot strings: gnuplot reads each back as one string and runs nothing", "[runner][plots]") {
  const std::string gnuplot = mbobs::runner::findGnuplot();
  if (gnuplot.empty()) {
    WARN("gnuplot not found: only the text of the literals is checked");
    return;
  }
  Sandbox box;
  std::string script = "set print 'printed.txt'\n";
  std::string expected;
  for (int byte = 1; byte < 256; ++byte) {  // (0: gnuplot's lines are C strings; checked above)
    const std::string text = std::string("'x'") + static_cast<char>(byte) + kPayload + static_cast<char>(byte) +
                             "''`touch PWNED` @x \\";
    script += "print " + mbobs::runner::gnuplotString(text) + "\n";
    expected += shownAs(text) + "\n";
  }
  box.writeText("check.gp", script);
  const std::string command = "cd '" + box.work.string() + "' && '" + gnuplot + "' check.gp 2>gnuplot.err";
  CHECK(std::system(command.c_str()) == 0);
  INFO(readFile(box.work / "gnuplot.err"));
  CHECK(readFile(box.work / "printed.txt") == expected);
  CHECK_FALSE(fs::exists(box.work / "PWNED"));
}

TEST_CASE("a sensor set or model error named with a gnuplot command draws its plots and runs nothing",
          "[runner][plots]") {
  if (mbobs::runner::findGnuplot().empty()) {
    WARN("gnuplot not found: no plots to check");
    return;
  }
  Sandbox box;
  json study = smallStudy();
  const std::string hostile = std::string("x\n") + kPayload + "\n";
  study["sensor_sets"][0]["name"] = hostile;
  study["sensor_sets"].erase(1);
  study["filters"].erase(1);
  study["model_errors"] = json::array({{{"name", hostile + "m"}, {"kinds", {"gravity"}}},
                                        {{"name", "none"}, {"kinds", json::array()}}});
  study["duration"] = 0.1;
  study["repetitions"] = 1;
  study["timing_repetitions"] = 1;
  study["output"] = {{"plots", true}};
  box.write("hostile.json", study);
  const auto r = box.run("run hostile.json --out out");
  INFO(r.err);
  CHECK(r.exitCode == 0);
  CHECK_FALSE(fs::exists(box.work / "PWNED"));
  CHECK_FALSE(fs::exists(box.work / "out/PWNED"));
  CHECK_FALSE(fs::exists(box.work / "out/plots/PWNED"));
  CHECK(fs::exists(box.work / "out/plots/accuracy-vs-cost.png"));
  const std::string report = readFile(box.work / "out/report.md");
  CHECK_FALSE(contains(report, "plot(s) failed"));
  CHECK_FALSE(contains(report, "plot failed"));
  std::size_t pngs = 0;
  for (const auto& entry : fs::directory_iterator(box.work / "out/plots")) pngs += entry.path().extension() == ".png";
  CHECK(pngs == 3);  // two runs and the study
}

TEST_CASE("a run's plot shows the estimation error with the filter's ±2σ in the DOF's units and marks a divergence",
          "[runner][plots]") {
  mbobs::runner::RunResult run;
  run.filter = "DEKF";
  run.sensorSet = "gyro";
  run.model = "fourbar";
  run.dofNames = {"theta"};
  run.dt = 0.005;
  run.steps = 100;
  run.status = mbobs::runner::RunStatus::diverged;
  run.divergedAtStep = 37;
  const std::string script = mbobs::runner::runPlotScript("h.csv", "p.png", run);
  for (const char* part : {"estimate − truth (rad)", "estimate − truth (rad/s)", "estimate − truth (rad/s²)",
                           "'±2σ of the filter'", "using 1:($3-$2)", "using 1:(-2*$5):(2*$5)",
                           "T_DIVERGED = STATS_min + 37 * 0.005", "'diverged (step 37)'", "set key bmargin"})
    CHECK(contains(script, part));
  CHECK(mbobs::runner::dofUnit("x") == "m");
  CHECK(mbobs::runner::dofUnit("wheel_angle_fl") == "rad");
  run.status = mbobs::runner::RunStatus::ok;
  CHECK_FALSE(contains(mbobs::runner::runPlotScript("h.csv", "p.png", run), "diverged"));
}

TEST_CASE("an outputs plot labels units, marks a divergence and scales a diverged run by the reference", "[runner][plots]") {
  mbobs::runner::RunResult run;
  run.filter = "DEKF";
  run.sensorSet = "imu";
  run.model = "vehicle";
  run.dofNames = {"x"};
  run.outputNames = {"sideslip_rad", "yaw_rate_rad_s"};
  run.dt = 0.005;
  run.status = mbobs::runner::RunStatus::diverged;
  run.divergedAtStep = 74992;
  run.outputsUncorrectedRmse = {0.0117, 0.047};  // the log has references within the run
  const std::string script =
      mbobs::runner::outputPlotScript("h.csv", "p.png", run, {"sideslip_rad", "yaw_rate_rad_s"});
  INFO(script);
  for (const char* part : {"'sideslip (deg)'", "'yaw_rate (rad/s)'", "T_DIVERGED = STATS_min + 74992 * 0.005",
                           "'diverged (step 74992)'", "stats 'h.csv' skip 1 using (57.29577951308232*$13) name 'REFERENCE'",
                           "set yrange [REFERENCE_min - SPAN : REFERENCE_max + SPAN]", "set yrange [-SPAN : SPAN]"})
    CHECK(contains(script, part));
  CHECK(contains(script, "using 1:(57.29577951308232*$13) with lines lw 1 lc rgb '#d62728' title 'measured'"));
  // No reference within the run (NaN): no stats, which would stop gnuplot on a column of NaN.
  run.outputsUncorrectedRmse = {std::nan(""), 0.047};
  const std::string unreferenced =
      mbobs::runner::outputPlotScript("h.csv", "p.png", run, {"sideslip_rad", "yaw_rate_rad_s"});
  CHECK_FALSE(contains(unreferenced, "using (57.29577951308232*$13) name 'REFERENCE'"));
  CHECK(contains(unreferenced, "name 'REFERENCE'"));  // the yaw rate's reference is there
  CHECK(contains(unreferenced, "'diverged (step 74992)'"));
  run.status = mbobs::runner::RunStatus::ok;
  run.outputsUncorrectedRmse = {0.0117, 0.047};
  const std::string ok = mbobs::runner::outputPlotScript("h.csv", "p.png", run, {"sideslip_rad", "yaw_rate_rad_s"});
  CHECK_FALSE(contains(ok, "T_DIVERGED"));
  CHECK_FALSE(contains(ok, "yrange"));
}

TEST_CASE("the accuracy-against-cost plot: bars over the repetitions' range, the Pareto front, one legend",
          "[runner][plots]") {
  mbobs::runner::Experiment e;
  e.name = "study";
  e.sensorSets.resize(1);
  e.sensorSets[0].name = "gyro";
  e.modelErrors.resize(1);
  for (const char* name : {"A", "B", "C", "never"}) {
    e.filters.emplace_back();
    e.filters.back().name = name;
  }
  std::vector<mbobs::runner::RunResult> runs;
  const auto add = [&](int filter, double cost, double rmse) {
    mbobs::runner::RunResult r;
    r.done = true;
    r.spec.filter = filter;
    r.usPerStep = cost;
    r.dofNames = {"theta"};
    r.rmse = mbobs::runner::DofFigures{};
    r.rmse->position = rmse;
    runs.push_back(r);
  };
  add(0, 1.0, 0.2);  // A: cheap, two repetitions, mean 0.3, from 0.2 to 0.4
  add(0, 1.0, 0.4);
  add(1, 2.0, 0.1);  // B: dearer and better: on the front
  add(2, 3.0, 0.2);  // C: dearer than B and worse: not on it
  runs.push_back(runs.back());
  runs.back().status = mbobs::runner::RunStatus::diverged;  // no point for a run that diverged
  runs.back().spec.filter = 3;
  const auto plot = mbobs::runner::studyPlot(e, runs, "a.dat", "a.png");
  INFO(plot.data);
  CHECK(contains(plot.data, "\n0 1 0.3 0.2 0.4 2\n"));
  CHECK(contains(plot.data, "Pareto front\n1 0.3\n2 0.1\n\n"));
  CHECK(contains(plot.data, "\n3 NaN NaN NaN NaN 0\n"));
  CHECK(contains(plot.script, "index 4 using 1:2 with lines"));  // the front, after the 4 filter blocks
  CHECK(contains(plot.script, "using 2:3:4:5 with yerrorbars"));
  CHECK(contains(plot.script, "bars: smallest to largest"));
  CHECK(contains(plot.script, "cost (µs per filter step)"));
  CHECK(contains(plot.script, "position RMSE of the DOFs (rad)"));
  CHECK(contains(plot.script, "'never (no run to the end: not drawn)'"));
  std::size_t keys = 0;
  for (std::size_t at = plot.script.find("\nset key"); at != std::string::npos; at = plot.script.find("\nset key", at + 1))
    ++keys;
  CHECK(keys == 1);
}
