#pragma once
/// CPU time of the calling thread. Runs of a study or a `compare` share one
/// process, so process CPU time (std::clock) would count the other runs too.
/// With OpenCV limited to one thread (`run --opencv-threads 1`, the default)
/// all of a run's work happens on its own thread.
namespace skidvio {

/// Seconds of CPU the calling thread has used (CLOCK_THREAD_CPUTIME_ID).
double threadCpuSeconds();

}  // namespace skidvio
