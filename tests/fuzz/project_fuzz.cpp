// Annotation project files (annotation/project.h) on any bytes.
#include "annotation/project.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto path = lchf::fuzz::asFile(data, size, "project.json");
  lchf::fuzz::expectReturnOrDataError([&] { lchf::annotation::loadProject(path); });
  return 0;
}
