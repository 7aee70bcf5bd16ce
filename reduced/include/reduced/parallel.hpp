// Runs body(i) for i in [0, n) on `threads` std::threads (static interleaved split). Every
// reduced-model prediction owns its CVODE context and GSL workspaces, so predictions are independent.
#pragma once

#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace reduced {

inline void parallel_for(int n, int threads, const std::function<void(int)>& body) {
  if (threads < 1) threads = 1;
  std::exception_ptr error;
  std::mutex guard;
  std::vector<std::thread> pool;
  for (int w = 0; w < threads; ++w)
    pool.emplace_back([&, w] {
      try {
        for (int i = w; i < n; i += threads) body(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(guard);
        if (!error) error = std::current_exception();
      }
    });
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace reduced
