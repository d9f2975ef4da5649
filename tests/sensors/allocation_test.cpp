// measure() and jacobians() must not allocate: they run at every estimator step. Counts calls
// of malloc made from code linked into this binary (-Wl,--wrap=malloc in link.cmake, which
// covers the sensors' static libraries and the Eigen code inlined into them) and of the global
// operator new (replaced below, which covers std::string and other library allocations).
#include <catch2/catch.hpp>

#include <atomic>
#include <cstdlib>
#include <new>

#include "accelerometer.hpp"
#include "accelerometer_3pt.hpp"
#include "angle.hpp"
#include "encoder.hpp"
#include "gyroscope.hpp"
#include "sensor_test_support.hpp"
#include "support/address_sanitizer.hpp"
#include "velocity.hpp"

namespace {
std::atomic<long> allocations{0};
void* volatile sink = nullptr;  // keeps the control allocations below from being optimised out
}  // namespace

extern "C" void* __real_malloc(std::size_t size);
extern "C" void* __wrap_malloc(std::size_t size) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  return __real_malloc(size);
}

// Under AddressSanitizer the replaced operator new would hand ASan's free memory it did not
// allocate as new (alloc-dealloc-mismatch in every test of this binary): not replaced there, and
// the allocation test is skipped.
#if MBOBS_ADDRESS_SANITIZER
#define MBOBS_COUNT_ALLOCATIONS 0
#else
#define MBOBS_COUNT_ALLOCATIONS 1
// The replacement pair forwards to malloc/free; GCC's check of matching new/delete cannot see
// that the replaced operator new returns malloc'ed memory.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t size) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = __real_malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#endif

using namespace sensor_test;
namespace s = mbobs::sensors;

TEST_CASE("sensors: measure and jacobians do not allocate") {
  if (!MBOBS_COUNT_ALLOCATIONS) {
    WARN("allocation counting is disabled under AddressSanitizer");
    return;
  }
  std::mt19937 rng(31);
  for (const auto& model : models()) {
    SECTION(model->name()) {
      std::vector<std::unique_ptr<mbobs::Sensor>> sensors;
      for (const auto& body : model->planarBodies()) {
        sensors.push_back(make<s::Gyroscope>(*model, {{"attach", body.name}}));
        sensors.push_back(make<s::Angle>(*model, {{"attach", body.name}}));
        sensors.push_back(make<s::Accelerometer>(
            *model, {{"attach", body.name}, {"position_m", {2.0, 0.5}}, {"axis_angle_rad", 1.0}}));
        const bool secondMoves = !body.second.fixed;
        sensors.push_back(make<s::Accelerometer3pt>(
            *model, {{"attach", body.name}, {"point", secondMoves ? "second" : "first"}, {"jacobian", "exact"}}));
        sensors.push_back(make<s::Accelerometer3pt>(
            *model, {{"attach", body.name}, {"point", secondMoves ? "second" : "first"}, {"jacobian", "reference"}}));
      }
      sensors.push_back(make<s::Encoder>(*model, {{"attach", model->coordinateNames().back()}}));
      sensors.push_back(make<s::Velocity>(*model, {{"attach", model->coordinateNames().front()}}));
      const State st = randomState(*model, rng);
      const auto n = model->coordinateCount();
      Eigen::VectorXd y(1);
      Eigen::MatrixXd hq(1, n), hqp(1, n), hqpp(1, n);
      Eigen::MatrixXd big(4, n);  // a strided row block, as SensorSet passes
      const long before = allocations.load();
      for (const auto& sensor : sensors) {
        sensor->measure(st.q, st.qp, st.qpp, y);
        sensor->jacobians(st.q, st.qp, st.qpp, hq, hqp, hqpp);
        sensor->jacobians(st.q, st.qp, st.qpp, big.middleRows(1, 1), big.middleRows(2, 1),
                          big.middleRows(3, 1));
      }
      const long after = allocations.load();
      CHECK(after - before == 0);
      // The counter does count: an Eigen heap vector and a std::string both allocate.
      {
        Eigen::VectorXd heap(100);
        sink = heap.data();
        std::string text(100, 'x');
        sink = text.data();
        CHECK(allocations.load() - after >= 2);
      }
    }
  }
}
