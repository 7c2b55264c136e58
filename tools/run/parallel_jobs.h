#pragma once
/// Runs independent jobs on a few threads (what `skidvio compare` and
/// `skidvio montecarlo` do with their runs): each job by index, the next free
/// thread taking the next index, exceptions caught per job.
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace skidvio {

/// Threads to use for `requested` (<= 0: one per core, at least 1).
unsigned parallelThreads(int requested);

/// Calls job(i) for i in [0, n_jobs) on min(n_threads, n_jobs) threads (at
/// least one) and waits for all. Returns, per job, the what() of the exception
/// it threw, or an empty string when it returned. `job` must be safe to call
/// concurrently for different indices.
std::vector<std::string> runParallel(std::size_t n_jobs, unsigned n_threads,
                                     const std::function<void(std::size_t)>& job);

}  // namespace skidvio
