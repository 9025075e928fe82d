#pragma once
// A software triangle rasteriser for depth, normals, colour and instance ids.
//
// Why by hand: Debian 12's VTK renders only through X (no EGL, no OSMesa; see the platform
// notes), and the detector, the CLI and CI must render training views and masks with no
// display at all. A CPU rasteriser is headless, deterministic to the bit across machines
// (no driver in the loop), and fast enough for small object renders (bench/render_bench).
//
// Conventions (the OpenCV / BOP ones): camera x right, y down, z forward, millimetres; a pixel
// (u, v) with integer coordinates is sampled at its centre, i.e. at the point projecting to
// exactly (u, v) = (fx x/z + cx, fy y/z + cy). Depth is z along the optical axis (as in BOP's
// depth images), not the distance along the ray. Coverage follows the top-left fill rule, so
// triangles sharing an edge leave no cracks and cover no pixel twice. Triangles are clipped
// against the near plane in 3D; the far plane is applied per pixel.
#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

#include "geometry/camera.h"
#include "geometry/rigid3d.h"
#include "model/object_model.h"

namespace lchf {

struct RenderInstance {
  const ObjectModel* model = nullptr;
  Rigid3d cam_from_model;
};

struct RenderOptions {
  bool want_normals = false;  // CV_32FC3 unit normals in the camera frame
  bool want_colour = false;   // CV_8UC3 BGR, vertex colours with Lambert shading
  bool smooth_normals = true;  // interpolate vertex normals; false: flat face normals
  double near_mm = 1.0;        // geometry closer than this is clipped away
  double far_mm = 20000.0;     // and farther than this is not drawn
  // Direction towards the light in the camera frame (normalised internally). The default is a
  // light above and slightly behind the camera, which reads well on table-top scenes.
  Eigen::Vector3d light_towards = Eigen::Vector3d(0.0, -0.6, -1.0);
  double ambient = 0.35;  // colour = albedo * (ambient + diffuse * max(0, n . light))
  double diffuse = 0.65;
  cv::Vec3b background{0, 0, 0};
  cv::Vec3b default_albedo{180, 180, 180};  // BGR for models without vertex colours
};

struct RenderResult {
  cv::Mat depth_mm;     // CV_32F, 0 where nothing was drawn
  cv::Mat instance_id;  // CV_16U, 0 = background, k + 1 = instances[k]
  cv::Mat normals;      // CV_32FC3 (when asked for), zero where nothing was drawn
  cv::Mat colour;       // CV_8UC3 (when asked for)
  cv::Rect drawn;       // bounding box of the drawn pixels (empty when nothing was drawn)
};

RenderResult render(const Intrinsics& intrinsics, const std::vector<RenderInstance>& instances,
                    const RenderOptions& options = {});

// The same into `out`, reusing its buffers when their size and type fit and nothing else shares
// them: only the previously drawn rectangle is cleared. Rendering many views this way avoids
// allocating and zeroing ~10 MB per view, which dominated the cost of small object renders.
void renderInto(const Intrinsics& intrinsics, const std::vector<RenderInstance>& instances,
                const RenderOptions& options, RenderResult* out);

// A render's surface kept to be shaded later: the drawn box's depth and ids, and which face
// each pixel shows and where in it. The detector's verification renders the depth of every
// candidate pose but needs the colour of only the few whose depth agreement can still win;
// shading a kept surface gives what rendering the pose again with colour would, bit for bit,
// without rasterising it again.
struct KeptSurface {
  cv::Rect drawn;       // in the image; empty when nothing was drawn
  cv::Mat depth_mm;     // CV_32F, the drawn box
  cv::Mat instance_id;  // CV_16U
  cv::Mat face;         // CV_32S: the face in its instance's model
  cv::Mat bary;         // CV_32FC2: the weights of the face's vertices 1 and 2
};

// renderInto without normals or colour (whatever `options` asks), keeping the surface in `kept`.
void renderKeepingSurface(const Intrinsics& intrinsics, const std::vector<RenderInstance>& instances,
                          const RenderOptions& options, RenderResult* out, KeptSurface* kept);

// What renderInto(intrinsics, instances, options, out) gives, from the surface kept by
// renderKeepingSurface of the same instances: the depth and ids put back, the normals and
// colour `options` asks for shaded. Throws std::invalid_argument when `kept` does not fit the
// camera's image.
void shadeKeptSurface(const Intrinsics& intrinsics, const std::vector<RenderInstance>& instances,
                      const RenderOptions& options, const KeptSurface& kept, RenderResult* out);

// The full (amodal) mask of one instance alone: 255 where its surface projects.
cv::Mat renderMask(const Intrinsics& intrinsics, const RenderInstance& instance,
                   const RenderOptions& options = {});

}  // namespace lchf
