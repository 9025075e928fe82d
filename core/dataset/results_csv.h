#pragma once
// BOP results CSV: "scene_id,im_id,obj_id,score,R,t,time" with R as 9 space-separated numbers
// (row-major), t as 3 (millimetres), time in seconds (-1 when unknown, as the BOP toolkit does).
#include <filesystem>
#include <string>
#include <vector>

#include "geometry/rigid3d.h"

namespace lchf {

struct ResultRow {
  int scene_id = 0;
  int im_id = 0;
  int obj_id = 0;
  double score = 0.0;
  Rigid3d cam_from_model;
  double time_s = -1.0;
};

inline constexpr const char* kResultsCsvHeader = "scene_id,im_id,obj_id,score,R,t,time";

std::vector<ResultRow> readResultsCsv(const std::filesystem::path& path);
// The text of each row readResultsCsv returns, in its order (the header, empty lines and line
// ends dropped): what a merge copies, since reading projects R onto the nearest rotation.
std::vector<std::string> resultsCsvRowLines(const std::filesystem::path& path);
void writeResultsCsv(const std::filesystem::path& path, const std::vector<ResultRow>& rows);

}  // namespace lchf
