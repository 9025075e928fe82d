// Meshes (model/object_model.h): the project's own PLY checks, then assimp, on any bytes.
#include "fuzz_input.h"
#include "model/object_model.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto path = lchf::fuzz::asFile(data, size, "obj_000001.ply");
  lchf::fuzz::expectReturnOrDataError([&] { lchf::loadObjectModel(path, 1); });
  return 0;
}
