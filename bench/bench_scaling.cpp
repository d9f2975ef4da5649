// How the cost grows with the size of the mechanism, dense against sparse linear algebra:
//
//   ali3p/<dense|sparse>/<chain>/<N>      one ALI3-P step of the chain (Δt = 5 ms, from its
//                                         initial state, under gravity; reset every 400 steps)
//   errorEKF/<dense|sparse>/<chain>/<N>   one errorEKF step on the chain's estimation scenario
//                                         (as bench_filters), "linear_solver" forced
//
// for the closed chain (nbar-chain: one DOF, n = 2N + 1) and the pendulum chain (N DOFs,
// n = 3N). Counters: n, f, iterations/step (ALI3-P), allocs/step. The crossover of the two
// ALI3-P paths sets kSparseCoordinateThreshold (mbobs/linear_solver.hpp).
#include <map>

#include <benchmark/benchmark.h>

#include "bench_support.hpp"
#include "mbobs/dynamics.hpp"
#include "mbobs/kinematics.hpp"
#include "mbobs/simulation.hpp"

namespace {

struct StepCase {
  std::unique_ptr<mbobs::Model> model;
  mbobs::State initial;
};

void runAli3p(benchmark::State& st, const bench::ModelSpec& spec, mbobs::LinearSolverChoice choice) {
  const auto model = spec.make();
  mbobs::Kinematics kinematics(*model);
  const auto initial = mbobs::initialState(*model, kinematics);
  mbobs::Ali3pOptions options;
  options.linearSolver = choice;
  auto stepper = mbobs::makeAli3p(*model, options);
  mbobs::State state = initial;
  std::size_t k = 0;
  long iterations = 0, allocations = 0, notConverged = 0;
  try {
    for (auto _ : st) {
      if (k == bench::kSteps) {
        state = initial;
        stepper->reset();
        k = 0;
      }
      bench::allocations = 0;
      bench::counting = true;
      const auto report = stepper->step(state, bench::kDt);
      bench::counting = false;
      allocations += bench::allocations.load();
      iterations += report.iterations;
      if (!report.converged) ++notConverged;
      ++k;
      benchmark::DoNotOptimize(state.q.data());
      benchmark::ClobberMemory();
    }
  } catch (const std::exception& e) {
    bench::counting = false;
    st.SkipWithError(e.what());
    return;
  }
  st.counters["n"] = model->coordinateCount();
  st.counters["f"] = model->dofCount();
  st.counters["iterations/step"] = benchmark::Counter(static_cast<double>(iterations), benchmark::Counter::kAvgIterations);
  st.counters["allocs/step"] = benchmark::Counter(static_cast<double>(allocations), benchmark::Counter::kAvgIterations);
  st.counters["not_converged"] = static_cast<double>(notConverged);
  st.SetLabel(stepper->name());
}

#ifdef HAVE_MBOBS_FILTER_ERROREKF
void runErrorEkf(benchmark::State& st, const bench::ModelSpec& spec, const std::string& linearSolver) {
  static std::map<std::string, std::shared_ptr<bench::Scenario>> built;
  auto& sc = built[spec.name];
  if (!sc) sc = std::make_shared<bench::Scenario>(spec);
  auto setup = sc->setup;
  setup.parameters = {{"linear_solver", linearSolver}};
  mbobs::filters::ErrorEkf filter;
  std::size_t k = 0;
  long allocations = 0;
  try {
    filter.initialize(setup);
    for (auto _ : st) {
      if (k == bench::kSteps) {
        st.PauseTiming();
        filter.initialize(setup);
        k = 0;
        st.ResumeTiming();
      }
      bench::allocations = 0;
      bench::counting = true;
      filter.step(sc->readings[k]);
      bench::counting = false;
      allocations += bench::allocations.load();
      ++k;
      benchmark::DoNotOptimize(filter.estimate().q.data());
      benchmark::ClobberMemory();
    }
  } catch (const std::exception& e) {
    bench::counting = false;
    st.SkipWithError(e.what());
    return;
  }
  st.counters["n"] = sc->filterModel->coordinateCount();
  st.counters["f"] = sc->filterModel->dofCount();
  st.counters["allocs/step"] = benchmark::Counter(static_cast<double>(allocations), benchmark::Counter::kAvgIterations);
  st.counters["diverged"] = filter.estimate().q.allFinite() ? 0.0 : 1.0;
}
#endif

}  // namespace

int main(int argc, char** argv) {
  std::vector<bench::ModelSpec> specs;
#ifdef HAVE_MBOBS_MODEL_NBAR_CHAIN
  for (int links : {2, 4, 8, 12, 16, 24, 32, 48, 64, 96, 128}) specs.push_back(bench::nbarChain(links));
#endif
#ifdef HAVE_MBOBS_MODEL_PENDULUM_CHAIN
  for (int links : {2, 4, 8, 12, 16, 24, 32, 48, 64}) specs.push_back(bench::pendulumChain(links));
#endif
  const std::pair<const char*, mbobs::LinearSolverChoice> paths[] = {
      {"dense", mbobs::LinearSolverChoice::dense}, {"sparse", mbobs::LinearSolverChoice::sparse}};
  for (const auto& spec : specs)
    for (const auto& [path, choice] : paths)
      benchmark::RegisterBenchmark(
          ("ali3p/" + std::string(path) + "/" + spec.family + "/" + std::to_string(spec.links)).c_str(),
          [spec, choice = choice](benchmark::State& st) { runAli3p(st, spec, choice); })
          ->Unit(benchmark::kMicrosecond);
#ifdef HAVE_MBOBS_FILTER_ERROREKF
  for (const auto& spec : specs) {
    if (spec.family != "nbar-chain") continue;  // the fixed-DOF family
    for (const auto& [path, choice] : paths)
      benchmark::RegisterBenchmark(
          ("errorEKF/" + std::string(path) + "/" + spec.family + "/" + std::to_string(spec.links)).c_str(),
          [spec, p = std::string(path)](benchmark::State& st) { runErrorEkf(st, spec, p); })
          ->Unit(benchmark::kMicrosecond);
  }
#endif
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
