// DetectorOptions::validate: what the CLI, the studio and detect() check before a detection.
#include "lchf/detector.h"

namespace lchf::detector {

std::string DetectorOptions::validate() const {
  if (stride_px < 1 || stride_px > 64) return "stride_px: must be 1 to 64";
  if (iterations < 0 || iterations > 20) return "iterations: must be 0 to 20";
  if (max_hypotheses < 1 || max_hypotheses > 100) return "max_hypotheses: must be 1 to 100";
  if (!(min_score >= 0.0)) return "min_score: must be >= 0";
  if (!(vote_sigma_px >= 0.0)) return "vote_sigma_px: must be >= 0";
  if (!(translation_bandwidth > 0.0)) return "translation_bandwidth: must be positive";
  if (!(rotation_bandwidth_deg > 0.0)) return "rotation_bandwidth_deg: must be positive";
  if (!(foreground_radius > 0.0)) return "foreground_radius: must be positive";
  if (trees_per_iteration < 0) return "trees_per_iteration: must be >= 0";
  if (!(foreground_update_rate > 0.0 && foreground_update_rate <= 1.0)) return "foreground_update_rate: must be in (0, 1]";
  if (verify_rotations < 0 || verify_rotations > 20) return "verify_rotations: must be 0 to 20";
  if (pose_search < 0 || pose_search > 20) return "pose_search: must be 0 to 20";
  if (axis_turns < 0 || axis_turns > 360) return "axis_turns: must be 0 to 360";
  if (explain_away_passes < 0 || explain_away_passes > 10) return "explain_away_passes: must be 0 to 10";
  if (!(explained_overlap >= 0.0 && explained_overlap <= 1.0)) return "explained_overlap: must be in [0, 1]";
  if (in_plane_search != 1 && in_plane_search != 2 && in_plane_search != 4 && in_plane_search != 8)
    return "in_plane_search: must be 1, 2, 4 or 8";
  if (!(min_verification >= 0.0 && min_verification <= 1.0)) return "min_verification: must be in [0, 1]";
  if (!(min_vote_score >= 0.0)) return "min_vote_score: must be >= 0";
  if (!(min_silhouette_contrast >= 0.0 && min_silhouette_contrast <= 1.0)) return "min_silhouette_contrast: must be in [0, 1]";
  if (!(verify_tolerance_mm > 0.0)) return "verify_tolerance_mm: must be positive";
  if (!(render_cell >= 0.0 && render_cell <= 0.2)) return "render_cell: must be in [0, 0.2]";
  return "";
}

}  // namespace lchf::detector
