// Forest files (.lchf, lchf/forest_io.h) on any bytes.
#include "fuzz_input.h"
#include "lchf/forest_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto path = lchf::fuzz::asFile(data, size, "forest.lchf");
  lchf::fuzz::expectReturnOrDataError([&] { lchf::detector::loadForest(path); });
  return 0;
}
