#pragma once
/// What every fuzz target shares (test/fuzz/README.md): the parsers take
/// paths, so each input is written to a file first, and the documented
/// promises of the stamped readers are checked on what they return.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include "core/error.h"
#include "core/pose.h"
#include "core/types.h"

namespace skidvio::fuzz {

/// A folder of this process only, created on first use and removed at a
/// normal exit: the fuzzer and the ctest replays may run several processes
/// at once.
inline const std::filesystem::path& scratchDir() {
  struct Scratch {
    std::filesystem::path dir =
        std::filesystem::temp_directory_path() / ("skidvio_fuzz_" + std::to_string(::getpid()));
    Scratch() { std::filesystem::create_directories(dir); }
    ~Scratch() {
      std::error_code ec;
      std::filesystem::remove_all(dir, ec);
    }
  };
  static const Scratch scratch;
  return scratch.dir;
}

/// Writes the input as `name` in the scratch folder (replacing it) and
/// returns its path. The name matters where the reader looks at it (".csv").
inline std::filesystem::path writeInputFile(const std::uint8_t* data, std::size_t size, const std::string& name) {
  const std::filesystem::path path = scratchDir() / name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) {
    std::perror(("fuzz: cannot write " + path.string()).c_str());
    std::abort();
  }
  return path;
}

/// A broken promise of the code under test: abort, so the fuzzer keeps the input.
[[noreturn]] inline void violated(const char* promise) {
  std::fprintf(stderr, "fuzz: promise broken: %s\n", promise);
  std::abort();
}

/// No promise beyond the stamps (drainStamped's default).
struct NoSampleCheck {
  template <class Sample>
  void operator()(const Sample&) const {}
};

/// Reads every sample of a StampedCsvReader-like reader and checks what it
/// promises: timestamps >= 0 and strictly increasing (stamped_csv.h), and
/// whatever the format promises besides, through check(sample).
template <class Reader, class Check = NoSampleCheck>
std::size_t drainStamped(Reader& reader, const Check& check = {}) {
  typename Reader::Sample sample;
  std::size_t n = 0;
  TimeNs last = 0;
  while (reader.next(sample)) {
    if (sample.t_ns < 0) violated("timestamps are >= 0");
    if (n > 0 && sample.t_ns <= last) violated("timestamps strictly increase");
    check(sample);
    last = sample.t_ns;
    ++n;
  }
  return n;
}

/// A whole stamped-file target: the input as file `name` through a fresh
/// Reader, every sample checked by drainStamped, InputError the one
/// accepted failure.
template <class Reader, class Check = NoSampleCheck>
void readStampedFile(const std::uint8_t* data, std::size_t size, const std::string& name, const Check& check = {}) {
  const std::filesystem::path path = writeInputFile(data, size, name);
  try {
    Reader reader(path);
    drainStamped(reader, check);
  } catch (const InputError&) {
  }
}

/// What a pose read from a file promises (the quaternion is normalized on
/// read, numbers are finite): a finite position and an orthonormal rotation.
inline void checkPose(const Pose& T) {
  if (!T.p.allFinite()) violated("positions are finite");
  if (!((T.R.transpose() * T.R - Mat3::Identity()).norm() < 1e-9)) violated("rotations are orthonormal");
}

}  // namespace skidvio::fuzz
