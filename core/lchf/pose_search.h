#pragma once
// Beyond the paper: a rotation search around a vote peak, for objects whose rotation votes
// are too few or too spread to find their pose (a pile of cups in a bin: the peaks land near
// the cups, but their rotation modes are far off, and the true pose verifies well above where
// the modes do; docs/detector.md, "Tried and measured").
//
// The table holds, for every direction of a subdivided icosahedron, the object's surface
// visible from there (points back-projected from one render, so self-occlusion is right),
// relative to its bounding-box centre. The search turns each view's points about the ray
// through the peak in steps, places them around the peak on a small grid, and scores them
// against the measured depth; the best distinct poses are refined by a local search of the
// same score. They become further candidates for the rendering verification, which decides.
//
// Why a hand-written score and not ICP (PCL): the score reasons about visibility (a measured
// point in front of the model is an occluder and counts neither way; one behind it means the
// camera sees through where the object should be, and counts against), which is what a pile
// needs; ICP is pulled onto the occluders, and from a rotation far off it does not converge.
#include <memory>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "geometry/camera.h"
#include "lchf/modalities.h"
#include "model/object_model.h"

namespace lchf::detector {

struct PoseSearchTable {
  struct View {
    Eigen::Matrix3f cam_from_model;         // of the render (object centre on the optical axis)
    std::vector<Eigen::Vector3f> points;    // visible surface minus the centre, view camera frame
    std::vector<Eigen::Vector3f> chroma;    // their rendered chromaticity (b, g, r) / (b + g + r)
    // Just outside the silhouette (2-3 px), at the depth of the nearest surface inside it.
    std::vector<Eigen::Vector3f> ring;
  };
  std::vector<View> views;
  size_t coarse_views = 0;  // the first views, a coarser icosahedron's (its vertices come first)
  Eigen::Vector3f centre_in_model = Eigen::Vector3f::Zero();  // the bounding-box centre
  double diameter_mm = 0.0;
};

struct PoseSearchOptions {
  // The table's (buildPoseSearchTable; loadOrBuildPoseSearchTable always builds with these defaults):
  int view_level = 3;          // icosahedron subdivisions: 642 directions (~8 degrees apart)
  int coarse_view_level = 2;   // of which the coarse pass tries 162 (~17 degrees apart)
  int fine_points = 300;       // surface points per view (the refinement's; its coarse scales a third)
  // The search's (searchPoses, refinePose):
  int rolls = 24;              // turns about the ray (15 degrees)
  int coarse_points = 32;      // per view, for the coarse pass
  double grid_step = 0.1;      // x diameter: the 3 x 3 x 3 grid of centres around the peak
  double coarse_tolerance = 0.12;  // x diameter
  double fine_tolerance_mm = 10.0;
  int refined = 40;            // coarse poses refined
  int returned = 4;            // distinct refined poses returned
  double min_coarse = -2.0;    // no pose returned when the coarse pass's best scores less
};

// The image as the search reads it: per pixel the measured depth and its chromaticity
// (b, g, r) / (1 + b + g + r) in one 16-byte cell, built once per frame. A point's score then
// reads one cache line, not two, and divides nothing (the search scores millions of points per
// peak; the pixel reads were most of its time).
class PoseSearchImage {
 public:
  explicit PoseSearchImage(const Modalities& image);
  struct Cell {
    float z = 0.0f;  // 0: no measurement
    float b = 0.0f, g = 0.0f, r = 0.0f;
  };
  int cols() const { return cols_; }
  int rows() const { return rows_; }
  bool hasColour() const { return has_colour_; }
  const Cell* row(int v) const { return cells_.data() + static_cast<size_t>(v) * cols_; }
  bool empty() const { return cells_.empty(); }

 private:
  int cols_ = 0, rows_ = 0;
  bool has_colour_ = false;
  std::vector<Cell> cells_;
};

struct SearchedPose {
  Eigen::Quaternionf cam_from_model_rotation;
  Eigen::Vector3d centre_in_cam;  // of the bounding-box centre
  double score = 0.0;             // in [-1, 1]: depth agreement of the visible surface points
};

// Renders the views (deterministic). Throws std::invalid_argument for an empty mesh.
PoseSearchTable buildPoseSearchTable(const ObjectModel& model, const PoseSearchOptions& options = {});

// The table of a mesh from the disk cache (keyed by the mesh's content, not its address;
// lchf/pose_search_cache.h), else built and saved there. Nothing is kept in memory: the caller
// keeps it (lchf/detector_model.h). Safe to call from several threads and processes (the cache
// file is written atomically).
std::shared_ptr<const PoseSearchTable> loadOrBuildPoseSearchTable(const ObjectModel& model);

// The view that saw the object from where the camera sees it at this pose (camera frame): the
// one whose camera axis (model frame) is nearest the ray to the centre (model frame).
int nearestView(const PoseSearchTable& table, const Eigen::Matrix3f& cam_from_model_rotation, const Eigen::Vector3f& centre);

// How well the first `count` points of a view (minus the centre), placed by `rotation` about
// `centre` (camera frame), agree with the image (its depth and colour; colour may be empty):
// each point within `tolerance` of the measured depth adds (1 - (r / tolerance)^2) x
// (0.2 + 0.8 colour), where colour in [0, 1] says how close the measured chromaticity is to
// the rendered one (1 without colour; colour at this weight makes the search's best pose right
// more often than depth alone, and the normals' response as a further factor did not, so it
// was dropped; docs/detector.md, "Tried and measured"); each point
// where the measurement lies behind it by more subtracts 1 (the camera sees through where
// the object should be); occluded points and points without a measurement add nothing; each
// of the view's ring points (the same share of them as of its points) where a surface is
// measured within `tolerance` subtracts 0.5 (a surface beside the outline the pose leaves
// unexplained; with the ring the search's best pose is right more often than without, and a
// heavier weight gained nothing more). Divided by the point count.
double poseAgreement(const PoseSearchTable::View& view, size_t count, const Eigen::Matrix3f& rotation,
                     const Eigen::Vector3f& centre, const PoseSearchImage& image, const Intrinsics& k, float tolerance);

// The best `options.returned` distinct poses of the object near `peak_centre` (camera frame).
// `image` needs its depth; its colour is used when present.
std::vector<SearchedPose> searchPoses(const PoseSearchTable& table, const Eigen::Vector3d& peak_centre,
                                      const PoseSearchImage& image, const Intrinsics& k, const PoseSearchOptions& options = {});

// The local refinement of searchPoses alone, from a given pose (the table's view nearest to
// the direction the camera sees it from supplies the points).
SearchedPose refinePose(const PoseSearchTable& table, const Eigen::Quaternionf& cam_from_model_rotation,
                        const Eigen::Vector3d& centre_in_cam, const PoseSearchImage& image, const Intrinsics& k,
                        const PoseSearchOptions& options = {});

}  // namespace lchf::detector
