#pragma once
// The forest file (.lchf): a versioned binary format.
//
//   bytes 0-7    magic "LCHFFRST"
//   bytes 8-11   format version (uint32, little endian); readers refuse newer versions
//   bytes 12-19  payload size in bytes (uint64)
//   bytes 20-23  CRC-32 of the payload
//   payload      object id, diameter, centre, bounding box, every parameter, then the trees
//
// Loading a truncated, corrupted, foreign or newer-version file throws DataError naming the
// file and the problem; saving is atomic.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "lchf/forest.h"

namespace lchf::detector {

constexpr uint32_t kForestFormatVersion = 3;  // 2: training.simulate_sensor, sensor_seed; 3: background priors

void saveForest(const std::filesystem::path& path, const Forest& forest);
Forest loadForest(const std::filesystem::path& path);
// Several forests, read side by side (about 50 ms each for a LINEMOD object); the first
// file's error is thrown.
std::vector<std::shared_ptr<const Forest>> loadForests(const std::vector<std::string>& paths);

uint32_t crc32(const void* data, size_t size);

}  // namespace lchf::detector
