#pragma once
// Shared by the fuzz targets: the input written to a file of a given extension (the readers
// under test take paths), and the rule of what a reader may do with bad input: throw one of
// HFDIB-VDB's typed errors (InputError, IoError; engine/Errors.h). Any other exception, a crash
// or a sanitizer report is a finding.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "engine/Errors.h"
#include "engine/Log.h"

namespace hfdib::fuzz {

/// This process's scratch folder, /tmp/hfdib_fuzz_<pid>.
inline std::string scratch() {
  const std::string dir = "/tmp/hfdib_fuzz_" + std::to_string(getpid());
  std::filesystem::create_directories(dir);
  return dir;
}

/// Writes data to scratch()/input<suffix> and returns the path.
inline std::string writeInput(const uint8_t* data, size_t size, const std::string& suffix) {
  const std::string path = scratch() + "/input" + suffix;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
  return path;
}

/// Runs f; the typed errors of bad input are the expected outcome.
template <class F>
void expectCleanErrors(F&& f) {
  try {
    f();
  } catch (const InputError&) {
  } catch (const IoError&) {
  }
}

/// Quiet logging (the readers log what they read).
inline void quiet() { setVerbosity("quiet"); }

}  // namespace hfdib::fuzz
