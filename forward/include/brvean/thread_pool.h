// The one way brvean runs work in parallel threads (calibration's Jacobian
// columns, identification's priors, sweeps): job(0) .. job(n - 1) on up to
// `threads` threads (the calling thread among them), each index exactly once.
// After a job throws, no new jobs start; the first exception is rethrown
// once the running ones have finished. While the calling thread waits for
// the others it polls the interrupt hook (brvean/interrupt.h) every 50 ms:
// a stop asked then starts no new job and is rethrown as Interrupted (the
// running jobs see it at their own polls). Results must not depend on which
// thread ran a job (each job writes only its own outputs), so parallel runs
// equal sequential ones bit for bit.
#pragma once

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <system_error>
#include <thread>
#include <vector>

#include "brvean/interrupt.h"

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
  std::mutex done_mutex;
  std::condition_variable done;
  int running = 0;
  for (int t = 1; t < count; ++t) {
    {
      std::lock_guard<std::mutex> lock(done_mutex);
      ++running;
    }
    try {
      pool.emplace_back([&] {
        worker();
        std::lock_guard<std::mutex> lock(done_mutex);
        --running;
        done.notify_one();
      });
    } catch (const std::system_error&) {
      // The system refused another thread: go on with those started.
      std::lock_guard<std::mutex> lock(done_mutex);
      --running;
      break;
    }
  }
  worker();
  {
    std::unique_lock<std::mutex> lock(done_mutex);
    while (running > 0)
      if (!done.wait_for(lock, std::chrono::milliseconds(50), [&] { return running == 0; })) {
        lock.unlock();
        const bool stop = InterruptRequested();
        lock.lock();
        if (stop && !failed) {
          std::lock_guard<std::mutex> error_lock(error_mutex);
          if (!error) error = std::make_exception_ptr(Interrupted());
          failed = true;
        }
      }
  }
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace brvean
