#include "tools/run/parallel_jobs.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <thread>

namespace skidvio {

unsigned parallelThreads(int requested) {
  if (requested > 0) return static_cast<unsigned>(requested);
  return std::max(1u, std::thread::hardware_concurrency());
}

std::vector<std::string> runParallel(std::size_t n_jobs, unsigned n_threads,
                                     const std::function<void(std::size_t)>& job) {
  std::vector<std::string> errors(n_jobs);
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    for (std::size_t i = next++; i < n_jobs; i = next++) {
      try {
        job(i);
      } catch (const std::exception& e) {
        errors[i] = e.what();
        if (errors[i].empty()) errors[i] = "unknown error";
      } catch (...) {
        errors[i] = "unknown error";
      }
    }
  };
  const std::size_t threads_wanted = std::min<std::size_t>(std::max(1u, n_threads), n_jobs);
  std::vector<std::thread> threads;
  for (std::size_t t = 0; t < threads_wanted; ++t) threads.emplace_back(worker);
  for (std::thread& t : threads) t.join();
  return errors;
}

}  // namespace skidvio
