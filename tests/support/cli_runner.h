#pragma once
// Runs the `lchf` binary of this build (LCHF_LCHF_BINARY, defined for core_tests) as a shell
// would, its output in `log` and in `*text`; returns its exit status (-1 when killed).
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace lchf::test {

inline int runLchf(const std::string& arguments, const std::filesystem::path& log, std::string* text) {
  const int status = std::system((std::string(LCHF_LCHF_BINARY) + " " + arguments + " > " + log.string() + " 2>&1").c_str());
  std::ifstream in(log);
  text->assign((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace lchf::test
