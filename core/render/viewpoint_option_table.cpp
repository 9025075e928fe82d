#include "render/viewpoint_option_table.h"

// Each row names only the fields it sets (see lchf/detector_option_table.cpp for why).
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"

namespace lchf {

const std::vector<OptionSpec<ViewpointOptions>>& viewpointOptionTable() {
  using O = ViewpointOptions;
  static const std::vector<OptionSpec<O>> table = {
      {.member = "level", .flag = "level", .label = "Viewpoint level",
       .help = "Icosahedron subdivision level of the training views: 12, 42, 162, 642 or 2562 directions",
       .field = &O::level, .low = 0, .high = 4},
      {.member = "in_plane_rotations", .flag = "in-plane", .label = "In-plane rotations",
       .help = "Camera rolls per viewpoint, evenly over 360 degrees", .field = &O::in_plane_rotations, .low = 1,
       .high = 72},
      {.member = "upper_hemisphere_only", .flag = "upper-hemisphere", .label = "Upper hemisphere only",
       .help = "Train on views from above only (objects standing on a table)", .field = &O::upper_hemisphere_only},
  };
  return table;
}

}  // namespace lchf
