// A fixed number of steps of one bench_filters case, for instruction counts under callgrind
// (deterministic, unlike wall-clock time on a shared machine):
//
//   bench_steps MODEL sim|FILTER [STEPS] [FILTER-PARAMETERS-JSON]
//
// builds the case's scenario as bench_filters does (bench_support.hpp), then runs STEPS steps
// (default 400, the 2 s of the scenario, at most that) of the bare ALI3-P simulation of the
// filter's model ("sim") or of the named filter (errorEKF with the case's own parameters where it
// has them: vehicle-imu), inside the function countedSteps. Count only
// those with
//
//   valgrind --tool=callgrind --toggle-collect='*countedSteps*' build/bin/bench_steps fourbar errorEKF
//
// and divide the instructions by STEPS. Prints the model size, the Newton iterations per step
// (sim, errorEKF) and a checksum of the final estimate (to compare variants).
#include <cstdio>
#include <string>

#include "bench_support.hpp"
#include "mbobs/dynamics.hpp"

namespace {

// Kept out of line so that callgrind can collect exactly these steps.
__attribute__((noinline)) long countedSteps(mbobs::TimeStepper* stepper, mbobs::Filter* filter,
                                            mbobs::State& state, const std::vector<mbobs::Measurement>& readings,
                                            std::size_t steps) {
  long iterations = 0;
  for (std::size_t k = 0; k < steps; ++k) {
    if (stepper)
      iterations += stepper->step(state, bench::kDt).iterations;
    else
      filter->step(readings[k]);
  }
  return iterations;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s MODEL sim|FILTER [STEPS] [FILTER-PARAMETERS-JSON]\n", argv[0]);
    return 2;
  }
  const std::string modelName = argv[1], caseName = argv[2];
  std::size_t steps = argc > 3 ? std::stoul(argv[3]) : bench::kSteps;
  if (steps > bench::kSteps) steps = bench::kSteps;
  try {
    const auto models = bench::benchmarkModels();
    const bench::ModelSpec* spec = nullptr;
    for (const auto& m : models)
      if (m.name == modelName) spec = &m;
    if (!spec) {
      std::fprintf(stderr, "bench_steps: unknown model '%s'\n", modelName.c_str());
      return 2;
    }
    bench::Scenario scenario(*spec);
    mbobs::State state = scenario.setup.initial;
    std::unique_ptr<mbobs::TimeStepper> stepper;
    std::unique_ptr<mbobs::Filter> filter;
    if (caseName == "sim") {
      stepper = mbobs::makeFormulation(*scenario.filterModel, "ali3p");
      stepper->reset();
    } else {
      for (const auto& f : bench::filters())
        if (f.name == caseName) {
          filter = f.make();
          scenario.setup.parameters =
              f.name == "errorEKF" && !spec->errorEkfParameters.is_null() ? spec->errorEkfParameters : f.parameters;
        }
      if (!filter) {
        std::fprintf(stderr, "bench_steps: unknown filter '%s'\n", caseName.c_str());
        return 2;
      }
      if (argc > 4) scenario.setup.parameters = nlohmann::json::parse(argv[4]);
      filter->initialize(scenario.setup);
    }
    long iterations = countedSteps(stepper.get(), filter.get(), state, scenario.readings, steps);
#ifdef HAVE_MBOBS_FILTER_ERROREKF
    if (auto* e = dynamic_cast<mbobs::filters::ErrorEkf*>(filter.get())) iterations = e->phaseTimes().dynamicsIterations;
#endif
    const mbobs::State& last = filter ? filter->estimate() : state;
    std::printf("model %s case %s n %d f %d steps %zu iterations/step %.4f checksum %.12e\n", modelName.c_str(),
                caseName.c_str(), scenario.filterModel->coordinateCount(), scenario.filterModel->dofCount(), steps,
                static_cast<double>(iterations) / static_cast<double>(steps), last.q.sum() + last.qp.sum());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_steps: %s\n", e.what());
    return 1;
  }
  return 0;
}
