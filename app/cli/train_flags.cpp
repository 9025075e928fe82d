#include "train_flags.h"

#include "lchf/train_option_table.h"
#include "option_flags.h"

namespace lchf::cli {

void addTrainFlags(CLI::App* cmd, detector::TrainRequest* request, std::string* feature_set) {
  cmd->add_option("--radius", request->training.viewpoints.radii_mm, "training view distance(s) in mm")->capture_default_str();
  cmd->add_option("--features", *feature_set, "rgbd, rgb (gradients only) or depth (normals only)")
      ->check(CLI::IsMember({"rgbd", "rgb", "depth"}))
      ->capture_default_str();
  addOptionFlags<detector::TrainRequest>(cmd, detector::trainOptionTable(), request, detector::describeTrainOption);
}

}  // namespace lchf::cli
