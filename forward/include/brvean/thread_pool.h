// The one way brvean runs work in parallel threads (calibration's Jacobian
// columns, identification's priors, sweeps): job(0) .. job(n - 1) on up to
// `threads` threads (the calling thread among them), each index exactly once.
// After a job throws, no new jobs start; the first exception is rethrown
// once the running ones have finished. Results must not depend on which
// thread ran a job (each job writes only its own outputs), so parallel runs
// equal sequential ones bit for bit.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <system_error>
#include <thread>
#include <vector>

namespace brvean {

// The machine's hardware threads (at least 1).
inline int HardwareThreads() { return std::max(1u, std::thread::hardware_concurrency()); }

// The threads ParallelFor(n, threads, ...) runs on: at most `threads`, at
// most 4 per hardware thread, at most one per job, at least 1.
inline int PoolThreads(size_t n, int threads) {
  return std::max(1, std::min<int>(std::min(threads, HardwareThreads() * 4), static_cast<int>(std::min<size_t>(n, 1u << 30))));
}

inline void ParallelFor(size_t n, int threads, const std::function<void(size_t)>& job) {
  std::atomic<size_t> next{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto worker = [&] {
    for (size_t i = next++; i < n && !failed; i = next++) {
      try {
        job(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        failed = true;
      }
    }
  };
  const int count = PoolThreads(n, threads);
  std::vector<std::thread> pool;
  pool.reserve(count - 1);
  try {
    for (int t = 1; t < count; ++t) pool.emplace_back(worker);
  } catch (const std::system_error&) {
    // The system refused another thread: go on with those started.
  }
  worker();
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace brvean
