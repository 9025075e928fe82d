// Depth, colour and mask images (dataset/images.h) on any bytes: the first byte picks the kind.
#include "dataset/images.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const int kind = data[0] % 3;
  const auto path = lchf::fuzz::asFile(data + 1, size - 1, kind == 1 ? "colour.jpg" : "image.png");
  lchf::fuzz::expectReturnOrDataError([&] {
    if (kind == 0) lchf::readDepthImage(path, 0.1);
    else if (kind == 1) lchf::readColourImage(path);
    else lchf::readMaskImage(path);
  });
  return 0;
}
