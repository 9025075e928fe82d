#include "render/rasterizer.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace lchf {
namespace {

// A vertex after the model-to-camera transform, with what the shading pass needs.
struct ClipVertex {
  Eigen::Vector3f p;     // camera frame
  int face = -1;         // source face (for the deferred shading pass)
  Eigen::Vector3f bary;  // barycentric coordinates in the source face (model space)
};

// Per-pixel record of the nearest surface, shaded after all triangles are drawn (deferred
// shading), so normals and colours are computed once per visible pixel, not per fragment.
// Kept per thread and cleared only where the previous render drew.
struct SurfaceBuffer {
  cv::Mat face;  // CV_32S, face index in its instance's model
  cv::Mat bary;  // CV_32FC2: weights of the face's vertices 1 and 2 (vertex 0: 1 - both)
};

// Makes `m` a zero image of the given size and type, reusing its memory when possible.
void prepareZeroed(cv::Mat* m, int rows, int cols, int type, const cv::Rect& dirty) {
  const bool reusable = m->rows == rows && m->cols == cols && m->type() == type && m->u != nullptr &&
                        m->u->refcount == 1 && m->isContinuous();
  if (reusable) {
    if (dirty.area() > 0) (*m)(dirty).setTo(0);
  } else {
    *m = cv::Mat::zeros(rows, cols, type);
  }
}

class Rasterizer {
 public:
  Rasterizer(const Intrinsics& k, const RenderOptions& options, RenderResult* out, SurfaceBuffer* surface)
      : k_(k), options_(options), out_(out), surface_(surface) {}

  void drawInstance(const RenderInstance& instance, uint16_t id) {
    const ObjectModel& model = *instance.model;
    // A back face of an outward-wound mesh winds clockwise on the screen (x right, y down):
    // its signed area below is positive.
    skipped_sign_ = model.winding == ObjectModel::Winding::kOutward ? 1 : model.winding == ObjectModel::Winding::kInward ? -1 : 0;
    const Eigen::Matrix3f r = instance.cam_from_model.rotation.cast<float>();
    const Eigen::Vector3f t = instance.cam_from_model.translation.cast<float>();
    const float fx = static_cast<float>(k_.fx), fy = static_cast<float>(k_.fy);
    const float cx = static_cast<float>(k_.cx), cy = static_cast<float>(k_.cy);
    // Each vertex is projected once, not once per face that uses it (about six): the meshes
    // are fine enough that most faces cover no pixel centre, and for those the projection and
    // the bounding-box test are all the work. The figures are the ones drawTriangle computed
    // per face, so the image is the same bit for bit.
    cam_points_.resize(model.vertices.size());
    screen_.resize(model.vertices.size());
    for (size_t i = 0; i < model.vertices.size(); ++i) {
      const Eigen::Vector3f p = r * model.vertices[i] + t;
      cam_points_[i] = p;
      const float inv_z = 1.0f / p.z();
      screen_[i] = {fx * p.x() * inv_z + cx, fy * p.y() * inv_z + cy, inv_z};
    }
    const float near = static_cast<float>(options_.near_mm);
    const float far = static_cast<float>(options_.far_mm);
    const float right = static_cast<float>(k_.width - 1), bottom = static_cast<float>(k_.height - 1);
    for (size_t f = 0; f < model.faces.size(); ++f) {
      const auto& face = model.faces[f];
      const Eigen::Vector3f& p0 = cam_points_[face[0]];
      const Eigen::Vector3f& p1 = cam_points_[face[1]];
      const Eigen::Vector3f& p2 = cam_points_[face[2]];
      const float zmin = std::min({p0.z(), p1.z(), p2.z()});
      const float zmax = std::max({p0.z(), p1.z(), p2.z()});
      if (zmax < near || zmin > far) continue;
      if (zmin < near) {
        std::array<ClipVertex, 3> tri;
        for (int k = 0; k < 3; ++k) tri[k] = {cam_points_[face[k]], static_cast<int>(f), Eigen::Vector3f::Unit(k)};
        drawNearClipped(tri, near, id);
        continue;
      }
      const Screen& s0 = screen_[face[0]];
      const Screen& s1 = screen_[face[1]];
      const Screen& s2 = screen_[face[2]];
      // The face's box holds no pixel centre (ceil(min) > floor(max), or off the image):
      // drawTriangle would draw nothing.
      const float xmin = std::min({s0.x, s1.x, s2.x}), xmax = std::max({s0.x, s1.x, s2.x});
      const float ymin = std::min({s0.y, s1.y, s2.y}), ymax = std::max({s0.y, s1.y, s2.y});
      if (std::ceil(xmin) > std::floor(xmax) || std::ceil(ymin) > std::floor(ymax) || xmax < 0.0f || ymax < 0.0f ||
          xmin > right || ymin > bottom) {
        continue;
      }
      const ClipVertex v0{p0, static_cast<int>(f), Eigen::Vector3f::UnitX()};
      const ClipVertex v1{p1, static_cast<int>(f), Eigen::Vector3f::UnitY()};
      const ClipVertex v2{p2, static_cast<int>(f), Eigen::Vector3f::UnitZ()};
      const ClipVertex* v[3] = {&v0, &v1, &v2};
      float sx[3] = {s0.x, s1.x, s2.x}, sy[3] = {s0.y, s1.y, s2.y}, inv_z[3] = {s0.inv_z, s1.inv_z, s2.inv_z};
      drawProjected(v, sx, sy, inv_z, id);
    }
  }

  cv::Rect drawn() const {
    return x_max_ < x_min_ ? cv::Rect() : cv::Rect(x_min_, y_min_, x_max_ - x_min_ + 1, y_max_ - y_min_ + 1);
  }

 private:
  // Sutherland-Hodgman against the plane z = near: the polygon keeps at most 4 vertices.
  void drawNearClipped(const std::array<ClipVertex, 3>& tri, float near, uint16_t id) {
    std::array<ClipVertex, 4> out;
    int count = 0;
    for (int i = 0; i < 3; ++i) {
      const ClipVertex& a = tri[i];
      const ClipVertex& b = tri[(i + 1) % 3];
      const bool a_in = a.p.z() >= near, b_in = b.p.z() >= near;
      if (a_in) out[count++] = a;
      if (a_in != b_in) {
        const float s = (near - a.p.z()) / (b.p.z() - a.p.z());
        ClipVertex c;
        c.p = a.p + s * (b.p - a.p);
        c.p.z() = near;
        c.face = a.face;
        c.bary = a.bary + s * (b.bary - a.bary);
        out[count++] = c;
      }
    }
    for (int i = 1; i + 1 < count; ++i) drawTriangle(out[0], out[i], out[i + 1], id);
  }

  void drawTriangle(const ClipVertex& v0, const ClipVertex& v1, const ClipVertex& v2, uint16_t id) {
    const float fx = static_cast<float>(k_.fx), fy = static_cast<float>(k_.fy);
    const float cx = static_cast<float>(k_.cx), cy = static_cast<float>(k_.cy);
    const ClipVertex* v[3] = {&v0, &v1, &v2};
    float sx[3], sy[3], inv_z[3];
    for (int i = 0; i < 3; ++i) {
      inv_z[i] = 1.0f / v[i]->p.z();
      sx[i] = fx * v[i]->p.x() * inv_z[i] + cx;
      sy[i] = fy * v[i]->p.y() * inv_z[i] + cy;
    }
    drawProjected(v, sx, sy, inv_z, id);
  }

  // Draws a face whose vertices are already projected: sx, sy in pixels, inv_z = 1 / z.
  void drawProjected(const ClipVertex* v[3], float sx[3], float sy[3], float inv_z[3], uint16_t id) {
    // Signed double area; make the triangle counter-clockwise in image coordinates.
    double area = (double(sx[1]) - sx[0]) * (double(sy[2]) - sy[0]) -
                  (double(sx[2]) - sx[0]) * (double(sy[1]) - sy[0]);
    if (area == 0.0 || !std::isfinite(area)) return;
    // A back face of a closed mesh is always behind a front face: skipping it draws the same
    // pixels for about half the set-ups (ObjectModel::winding).
    if (skipped_sign_ * area > 0.0) return;
    if (area < 0.0) {
      std::swap(v[1], v[2]);
      std::swap(sx[1], sx[2]);
      std::swap(sy[1], sy[2]);
      std::swap(inv_z[1], inv_z[2]);
      area = -area;
    }
    const int w = k_.width, h = k_.height;
    const int x0 = std::max(0, static_cast<int>(std::ceil(std::min({sx[0], sx[1], sx[2]}))));
    const int x1 = std::min(w - 1, static_cast<int>(std::floor(std::max({sx[0], sx[1], sx[2]}))));
    const int y0 = std::max(0, static_cast<int>(std::ceil(std::min({sy[0], sy[1], sy[2]}))));
    const int y1 = std::min(h - 1, static_cast<int>(std::floor(std::max({sy[0], sy[1], sy[2]}))));
    if (x0 > x1 || y0 > y1) return;

    // Edge i is opposite vertex i: e_i(p) = (b - a) x (p - a) with (a, b) = (v[i+1], v[i+2]).
    // Doubles keep the edge tests exact enough that shared edges agree bit for bit.
    double ea[3], eb[3], ec[3];
    bool top_left[3];
    for (int i = 0; i < 3; ++i) {
      const int a = (i + 1) % 3, b = (i + 2) % 3;
      ea[i] = -(double(sy[b]) - sy[a]);
      eb[i] = double(sx[b]) - sx[a];
      ec[i] = -(ea[i] * sx[a] + eb[i] * sy[a]);
      // Counter-clockwise in a y-down image: a "top" edge is horizontal going left (dy = 0,
      // dx < 0); a "left" edge goes down (dy > 0).
      const double dx = double(sx[b]) - sx[a], dy = double(sy[b]) - sy[a];
      top_left[i] = (dy == 0.0 && dx < 0.0) || dy > 0.0;
    }
    const double inv_area = 1.0 / area;
    const float near = static_cast<float>(options_.near_mm) * 0.9999f;
    const float far = static_cast<float>(options_.far_mm);
    const bool record = surface_ != nullptr;
    // Each row in chunks of up to 64 pixels: first the coverage of every pixel as a bit, with
    // no branch (the triangles here cover a few pixels of boxes twice as large, and a branch
    // per pixel on "inside" was mispredicted about every other time: most of the rasteriser's
    // cost), then only the covered pixels. The edge values are the same sums in the same order
    // as a per-pixel walk, so the image is the same bit for bit.
    constexpr int kChunk = 64;
    double edge0[kChunk], edge1[kChunk], edge2[kChunk];
    const bool tl0 = top_left[0], tl1 = top_left[1], tl2 = top_left[2];
    int drawn_y_min = std::numeric_limits<int>::max(), drawn_y_max = -1;
    for (int y = y0; y <= y1; ++y) {
      float* depth_row = out_->depth_mm.ptr<float>(y);
      uint16_t* id_row = out_->instance_id.ptr<uint16_t>(y);
      int* face_row = record ? surface_->face.ptr<int>(y) : nullptr;
      cv::Vec2f* bary_row = record ? surface_->bary.ptr<cv::Vec2f>(y) : nullptr;
      double e0 = ea[0] * x0 + eb[0] * y + ec[0];
      double e1 = ea[1] * x0 + eb[1] * y + ec[1];
      double e2 = ea[2] * x0 + eb[2] * y + ec[2];
      int row_min = std::numeric_limits<int>::max(), row_max = -1;
      for (int start = x0; start <= x1; start += kChunk) {
        const int n = std::min(kChunk, x1 - start + 1);
        uint64_t covered = 0;
        for (int i = 0; i < n; ++i, e0 += ea[0], e1 += ea[1], e2 += ea[2]) {
          edge0[i] = e0, edge1[i] = e1, edge2[i] = e2;
          const bool inside = ((e0 > 0.0) | ((e0 == 0.0) & tl0)) & ((e1 > 0.0) | ((e1 == 0.0) & tl1)) &
                              ((e2 > 0.0) | ((e2 == 0.0) & tl2));
          covered |= static_cast<uint64_t>(inside) << i;
        }
        for (; covered != 0; covered &= covered - 1) {
          const int i = std::countr_zero(covered);
          const int x = start + i;
          const float l0 = static_cast<float>(edge0[i] * inv_area);
          const float l1 = static_cast<float>(edge1[i] * inv_area);
          const float l2 = static_cast<float>(edge2[i] * inv_area);
          // Perspective-correct: 1/z is affine in screen space.
          const float iz = l0 * inv_z[0] + l1 * inv_z[1] + l2 * inv_z[2];
          const float z = 1.0f / iz;
          const float current = depth_row[x];  // 0 = empty
          if (z < near || z > far || (current != 0.0f && z >= current)) continue;
          depth_row[x] = z;
          id_row[x] = id;
          row_min = std::min(row_min, x), row_max = std::max(row_max, x);
          if (record) {
            const float w0 = l0 * inv_z[0] * z, w1 = l1 * inv_z[1] * z, w2 = l2 * inv_z[2] * z;
            const Eigen::Vector3f b = w0 * v[0]->bary + w1 * v[1]->bary + w2 * v[2]->bary;
            face_row[x] = v[0]->face;
            bary_row[x] = cv::Vec2f(b.y(), b.z());
          }
        }
      }
      if (row_max >= 0) {
        x_min_ = std::min(x_min_, row_min), x_max_ = std::max(x_max_, row_max);
        drawn_y_min = std::min(drawn_y_min, y), drawn_y_max = y;
      }
    }
    if (drawn_y_max >= 0) y_min_ = std::min(y_min_, drawn_y_min), y_max_ = std::max(y_max_, drawn_y_max);
  }

  const Intrinsics& k_;
  const RenderOptions& options_;
  RenderResult* out_;
  SurfaceBuffer* surface_;
  struct Screen {
    float x, y, inv_z;
  };
  std::vector<Eigen::Vector3f> cam_points_;
  std::vector<Screen> screen_;
  int skipped_sign_ = 0;  // faces whose signed screen area has this sign are not drawn (0: none)
  int x_min_ = std::numeric_limits<int>::max(), x_max_ = -1;
  int y_min_ = std::numeric_limits<int>::max(), y_max_ = -1;
};

void shade(const std::vector<RenderInstance>& instances, const RenderOptions& options,
           const SurfaceBuffer& surface, RenderResult* out) {
  const Eigen::Vector3f light = options.light_towards.normalized().cast<float>();
  // Each instance's rotation in float once, not once per pixel.
  std::vector<Eigen::Matrix3f> rotations(instances.size());
  for (size_t i = 0; i < instances.size(); ++i) rotations[i] = instances[i].cam_from_model.rotation.cast<float>();
  const cv::Rect r = out->drawn;
  for (int y = r.y; y < r.y + r.height; ++y) {
    const uint16_t* ids = out->instance_id.ptr<uint16_t>(y);
    const int* faces = surface.face.ptr<int>(y);
    const cv::Vec2f* barys = surface.bary.ptr<cv::Vec2f>(y);
    for (int x = r.x; x < r.x + r.width; ++x) {
      const uint16_t id = ids[x];
      if (id == 0) continue;
      const RenderInstance& inst = instances[id - 1];
      const ObjectModel& model = *inst.model;
      const auto& face = model.faces[faces[x]];
      const float b[3] = {1.0f - barys[x][0] - barys[x][1], barys[x][0], barys[x][1]};
      const Eigen::Matrix3f& rot = rotations[id - 1];
      Eigen::Vector3f n;
      if (options.smooth_normals && model.normals.size() == model.vertices.size()) {
        n = rot * (b[0] * model.normals[face[0]] + b[1] * model.normals[face[1]] + b[2] * model.normals[face[2]]);
      } else {
        n = rot * (model.vertices[face[1]] - model.vertices[face[0]]).cross(model.vertices[face[2]] - model.vertices[face[0]]);
      }
      const float len = n.norm();
      n = len > 0.0f ? Eigen::Vector3f(n / len) : Eigen::Vector3f(0.0f, 0.0f, -1.0f);
      if (options.want_normals) out->normals.at<cv::Vec3f>(y, x) = cv::Vec3f(n.x(), n.y(), n.z());
      if (options.want_colour) {
        float albedo[3] = {float(options.default_albedo[2]), float(options.default_albedo[1]),
                           float(options.default_albedo[0])};  // RGB
        if (model.colours.size() == model.vertices.size()) {
          for (int c = 0; c < 3; ++c) {
            albedo[c] = b[0] * model.colours[face[0]][c] + b[1] * model.colours[face[1]][c] +
                        b[2] * model.colours[face[2]][c];
          }
        }
        // Two-sided lighting: a surface seen from behind is lit like its front.
        const float lambert = std::abs(n.dot(light));
        const float k = static_cast<float>(options.ambient + options.diffuse * lambert);
        auto to8 = [](float v) { return static_cast<uint8_t>(std::clamp(v + 0.5f, 0.0f, 255.0f)); };
        out->colour.at<cv::Vec3b>(y, x) = cv::Vec3b(to8(albedo[2] * k), to8(albedo[1] * k), to8(albedo[0] * k));
      }
    }
  }
}

}  // namespace

namespace {

// Readies `out`'s buffers for a render of the options' outputs: reused when they fit, only the
// previous render's drawn box cleared; the colour filled with the background.
void prepareOutputs(const Intrinsics& intrinsics, const RenderOptions& options, RenderResult* out) {
  const int h = intrinsics.height, w = intrinsics.width;
  const cv::Rect dirty = out->drawn;
  prepareZeroed(&out->depth_mm, h, w, CV_32F, dirty);
  prepareZeroed(&out->instance_id, h, w, CV_16U, dirty);
  if (options.want_normals) {
    prepareZeroed(&out->normals, h, w, CV_32FC3, dirty);
  } else {
    out->normals.release();
  }
  if (options.want_colour) {
    const bool reuse = out->colour.rows == h && out->colour.cols == w && out->colour.type() == CV_8UC3 &&
                       out->colour.u != nullptr && out->colour.u->refcount == 1;
    if (reuse) {
      if (dirty.area() > 0) out->colour(dirty).setTo(options.background);
      // The background colour may differ from the last render's: refresh it everywhere then.
      if (out->colour.at<cv::Vec3b>(0, 0) != options.background) out->colour.setTo(options.background);
    } else {
      out->colour = cv::Mat(h, w, CV_8UC3, options.background);
    }
  } else {
    out->colour.release();
  }
  out->drawn = cv::Rect();
}

// The surface buffer is scratch: entries outside the drawn pixels are never read, so it is
// allocated once per thread and never cleared.
SurfaceBuffer& threadSurface(int rows, int cols) {
  thread_local SurfaceBuffer surface;
  if (surface.face.rows != rows || surface.face.cols != cols) {
    surface.face.create(rows, cols, CV_32S);
    surface.bary.create(rows, cols, CV_32FC2);
  }
  return surface;
}

void rasterise(const Intrinsics& intrinsics, const std::vector<RenderInstance>& instances, const RenderOptions& options,
               SurfaceBuffer* surface, RenderResult* out) {
  Rasterizer rasterizer(intrinsics, options, out, surface);
  for (size_t i = 0; i < instances.size(); ++i) {
    if (instances[i].model != nullptr) rasterizer.drawInstance(instances[i], static_cast<uint16_t>(i + 1));
  }
  out->drawn = rasterizer.drawn();
}

}  // namespace

void renderInto(const Intrinsics& intrinsics, const std::vector<RenderInstance>& instances,
                const RenderOptions& options, RenderResult* out) {
  prepareOutputs(intrinsics, options, out);
  const bool record_surface = options.want_normals || options.want_colour;
  SurfaceBuffer* surface = record_surface ? &threadSurface(intrinsics.height, intrinsics.width) : nullptr;
  rasterise(intrinsics, instances, options, surface, out);
  if (record_surface) shade(instances, options, *surface, out);
}

void renderKeepingSurface(const Intrinsics& intrinsics, const std::vector<RenderInstance>& instances,
                          const RenderOptions& options, RenderResult* out, KeptSurface* kept) {
  RenderOptions depth_only = options;
  depth_only.want_normals = depth_only.want_colour = false;
  prepareOutputs(intrinsics, depth_only, out);
  SurfaceBuffer& surface = threadSurface(intrinsics.height, intrinsics.width);
  rasterise(intrinsics, instances, depth_only, &surface, out);
  const cv::Rect r = out->drawn;
  kept->drawn = r;
  if (r.area() == 0) {
    kept->depth_mm.release(), kept->instance_id.release(), kept->face.release(), kept->bary.release();
    return;
  }
  out->depth_mm(r).copyTo(kept->depth_mm);
  out->instance_id(r).copyTo(kept->instance_id);
  surface.face(r).copyTo(kept->face);
  surface.bary(r).copyTo(kept->bary);
}

void shadeKeptSurface(const Intrinsics& intrinsics, const std::vector<RenderInstance>& instances,
                      const RenderOptions& options, const KeptSurface& kept, RenderResult* out) {
  prepareOutputs(intrinsics, options, out);
  const cv::Rect r = kept.drawn & cv::Rect(0, 0, intrinsics.width, intrinsics.height);
  if (r != kept.drawn || kept.depth_mm.size() != r.size()) {
    throw std::invalid_argument("shadeKeptSurface: the kept render does not fit a " + std::to_string(intrinsics.width) + "x" +
                                std::to_string(intrinsics.height) + " camera");
  }
  if (r.area() == 0) return;  // nothing was drawn
  kept.depth_mm.copyTo(out->depth_mm(r));
  kept.instance_id.copyTo(out->instance_id(r));
  out->drawn = r;
  if (!options.want_normals && !options.want_colour) return;
  SurfaceBuffer& surface = threadSurface(intrinsics.height, intrinsics.width);
  kept.face.copyTo(surface.face(r));
  kept.bary.copyTo(surface.bary(r));
  shade(instances, options, surface, out);
}

RenderResult render(const Intrinsics& intrinsics, const std::vector<RenderInstance>& instances,
                    const RenderOptions& options) {
  RenderResult result;
  renderInto(intrinsics, instances, options, &result);
  return result;
}

cv::Mat renderMask(const Intrinsics& intrinsics, const RenderInstance& instance,
                   const RenderOptions& options) {
  RenderOptions depth_only = options;
  depth_only.want_normals = depth_only.want_colour = false;
  const RenderResult r = render(intrinsics, {instance}, depth_only);
  cv::Mat mask;
  cv::compare(r.instance_id, 0, mask, cv::CMP_GT);
  return mask;
}

}  // namespace lchf
