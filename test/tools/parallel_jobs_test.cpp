#include <catch2/catch.hpp>

#include <atomic>
#include <stdexcept>

#include "tools/run/parallel_jobs.h"

using namespace skidvio;

TEST_CASE("runParallel runs every job once and returns each job's error", "[study][parallel]") {
  for (unsigned threads : {1u, 3u, 64u}) {
    std::vector<std::atomic<int>> calls(10);
    const std::vector<std::string> errors = runParallel(10, threads, [&](std::size_t i) {
      ++calls[i];
      if (i % 4 == 1) throw std::runtime_error("job " + std::to_string(i));
    });
    REQUIRE(errors.size() == 10);
    for (std::size_t i = 0; i < 10; ++i) {
      CAPTURE(threads, i);
      CHECK(calls[i] == 1);
      CHECK(errors[i] == (i % 4 == 1 ? "job " + std::to_string(i) : std::string()));
    }
  }
  CHECK(runParallel(0, 2, [](std::size_t) { throw std::runtime_error("never"); }).empty());
  CHECK(parallelThreads(3) == 3u);
  CHECK(parallelThreads(0) >= 1u);
}
