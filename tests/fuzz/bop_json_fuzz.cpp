// The BOP JSON readers (dataset/bop_json.h) on any bytes: the first byte picks the file kind.
#include "dataset/bop_json.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const int kind = data[0] % 5;
  const auto path = lchf::fuzz::asFile(data + 1, size - 1, "bop.json");
  lchf::fuzz::expectReturnOrDataError([&] {
    switch (kind) {
      case 0: lchf::bop::readSceneCameras(path); break;
      case 1: lchf::bop::readSceneGt(path); break;
      case 2: lchf::bop::readSceneGtInfo(path); break;
      case 3: lchf::bop::readModelsInfo(path); break;
      default: lchf::bop::readDatasetCamera(path); break;
    }
  });
  return 0;
}
