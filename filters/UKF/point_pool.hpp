#pragma once
/// A fixed set of worker threads that runs work(j) for j = 0 … count − 1, point j on thread
/// j mod threads (thread 0 is the caller), and returns when all are done. Started once per run;
/// run() allocates nothing (the work is passed by reference, the threads wait on a condition
/// variable between calls). The first exception a point throws is rethrown by run().
#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace mbobs::filters {

class PointPool {
public:
  /// `threads` ≥ 1 in all, the caller's included.
  explicit PointPool(int threads);
  ~PointPool();
  PointPool(const PointPool&) = delete;
  PointPool& operator=(const PointPool&) = delete;
  int threads() const { return static_cast<int>(workers_.size()) + 1; }
  void run(long count, const std::function<void(long)>& work);

private:
  void serve(int thread);
  void runShare(int thread);

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable start_, done_;
  const std::function<void(long)>* work_ = nullptr;
  long count_ = 0, generation_ = 0;
  int pending_ = 0;
  bool stop_ = false;
  std::exception_ptr error_;
};

}  // namespace mbobs::filters
