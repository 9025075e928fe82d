#pragma once
// What every fuzz target shares: the input written to a file of this process (the readers take
// paths, as the program does), and the rule that a reader either returns or throws DataError,
// a typed error naming the file and the problem. Anything else (a crash, a sanitizer report, a
// hang, another exception) is a finding: the exception is reported and the process aborts, so
// that libFuzzer keeps the input.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>

#include "util/error.h"

namespace lchf::fuzz {

// The input as a file named `name` in a folder of this process.
inline std::filesystem::path asFile(const uint8_t* data, size_t size, const std::string& name) {
  static const std::filesystem::path dir = [] {
    const std::filesystem::path d = std::filesystem::temp_directory_path() / ("lchf_fuzz_" + std::to_string(getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  const std::filesystem::path path = dir / name;
  std::filesystem::create_directories(path.parent_path());  // `name` may name a folder too
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

// Runs `read`; DataError is the expected way to refuse bad input.
template <typename Read>
void expectReturnOrDataError(Read&& read) {
  try {
    read();
  } catch (const DataError&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "finding: an exception other than DataError: %s\n", e.what());
    std::abort();
  } catch (...) {
    std::fprintf(stderr, "finding: a non-standard exception\n");
    std::abort();
  }
}

}  // namespace lchf::fuzz
