#include "render/rasterizer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace lchf {
namespace {

// A vertex after the model-to-camera transform, with what the shading pass needs.
struct ClipVertex {
  Eigen::Vector3f p;  // camera frame
  int face = -1;      // source face (for the deferred shading pass)
  Eigen::Vector3f bary;  // barycentric coordinates in the source face (model space)
};

// Per-pixel record of the nearest surface, shaded after all triangles are drawn (deferred
// shading), so normals and colours are computed once per visible pixel, not per fragment.
struct GBuffer {
  cv::Mat depth;     // CV_32F, +inf where empty
  cv::Mat instance;  // CV_16U
  cv::Mat face;      // CV_32S
  cv::Mat bary;      // CV_32FC2: weights of the face's vertices 1 and 2 (0 = 1 - both)
};

class Rasterizer {
 public:
  Rasterizer(const Intrinsics& k, const RenderOptions& options, bool record_surface)
      : k_(k), options_(options), record_surface_(record_surface) {
    const int w = k.width, h = k.height;
    g_.depth = cv::Mat(h, w, CV_32F, cv::Scalar(std::numeric_limits<float>::infinity()));
    g_.instance = cv::Mat::zeros(h, w, CV_16U);
    if (record_surface_) {
      g_.face = cv::Mat(h, w, CV_32S, cv::Scalar(-1));
      g_.bary = cv::Mat::zeros(h, w, CV_32FC2);
    }
  }

  void drawInstance(const RenderInstance& instance, uint16_t id) {
    const ObjectModel& model = *instance.model;
    const Eigen::Matrix3f r = instance.cam_from_model.rotation.cast<float>();
    const Eigen::Vector3f t = instance.cam_from_model.translation.cast<float>();
    cam_points_.resize(model.vertices.size());
    for (size_t i = 0; i < model.vertices.size(); ++i) cam_points_[i] = r * model.vertices[i] + t;
    const float near = static_cast<float>(options_.near_mm);
    const float far = static_cast<float>(options_.far_mm);
    for (size_t f = 0; f < model.faces.size(); ++f) {
      const auto& face = model.faces[f];
      std::array<ClipVertex, 3> tri;
      for (int k = 0; k < 3; ++k) {
        tri[k].p = cam_points_[face[k]];
        tri[k].face = static_cast<int>(f);
        tri[k].bary = Eigen::Vector3f::Unit(k);
      }
      const float zmin = std::min({tri[0].p.z(), tri[1].p.z(), tri[2].p.z()});
      const float zmax = std::max({tri[0].p.z(), tri[1].p.z(), tri[2].p.z()});
      if (zmax < near || zmin > far) continue;
      if (zmin >= near) {
        drawTriangle(tri[0], tri[1], tri[2], id);
      } else {
        drawNearClipped(tri, near, id);
      }
    }
  }

  GBuffer& gbuffer() { return g_; }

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
    // Signed double area; make the triangle counter-clockwise in image coordinates.
    double area = (double(sx[1]) - sx[0]) * (double(sy[2]) - sy[0]) -
                  (double(sx[2]) - sx[0]) * (double(sy[1]) - sy[0]);
    if (area == 0.0 || !std::isfinite(area)) return;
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
    const float near = static_cast<float>(options_.near_mm);
    const float far = static_cast<float>(options_.far_mm);
    for (int y = y0; y <= y1; ++y) {
      float* depth_row = g_.depth.ptr<float>(y);
      uint16_t* id_row = g_.instance.ptr<uint16_t>(y);
      for (int x = x0; x <= x1; ++x) {
        double e[3];
        bool inside = true;
        for (int i = 0; i < 3 && inside; ++i) {
          e[i] = ea[i] * x + eb[i] * y + ec[i];
          inside = e[i] > 0.0 || (e[i] == 0.0 && top_left[i]);
        }
        if (!inside) continue;
        const float l0 = static_cast<float>(e[0] * inv_area);
        const float l1 = static_cast<float>(e[1] * inv_area);
        const float l2 = static_cast<float>(e[2] * inv_area);
        // Perspective-correct: 1/z is affine in screen space.
        const float iz = l0 * inv_z[0] + l1 * inv_z[1] + l2 * inv_z[2];
        const float z = 1.0f / iz;
        if (z < near * 0.9999f || z > far || z >= depth_row[x]) continue;
        depth_row[x] = z;
        id_row[x] = id;
        if (record_surface_) {
          const float w0 = l0 * inv_z[0] * z, w1 = l1 * inv_z[1] * z, w2 = l2 * inv_z[2] * z;
          const Eigen::Vector3f b = w0 * v[0]->bary + w1 * v[1]->bary + w2 * v[2]->bary;
          g_.face.at<int>(y, x) = v[0]->face;
          g_.bary.at<cv::Vec2f>(y, x) = cv::Vec2f(b.y(), b.z());
        }
      }
    }
  }

  const Intrinsics& k_;
  const RenderOptions& options_;
  bool record_surface_;
  GBuffer g_;
  std::vector<Eigen::Vector3f> cam_points_;
};

void shade(const std::vector<RenderInstance>& instances, const RenderOptions& options,
           const GBuffer& g, RenderResult* out) {
  const int h = g.depth.rows, w = g.depth.cols;
  if (options.want_normals) out->normals = cv::Mat::zeros(h, w, CV_32FC3);
  if (options.want_colour) out->colour = cv::Mat(h, w, CV_8UC3, options.background);
  const Eigen::Vector3f light = options.light_towards.normalized().cast<float>();
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const uint16_t id = g.instance.at<uint16_t>(y, x);
      if (id == 0) continue;
      const RenderInstance& inst = instances[id - 1];
      const ObjectModel& model = *inst.model;
      const auto& face = model.faces[g.face.at<int>(y, x)];
      const cv::Vec2f b12 = g.bary.at<cv::Vec2f>(y, x);
      const float b[3] = {1.0f - b12[0] - b12[1], b12[0], b12[1]};
      const Eigen::Matrix3f r = inst.cam_from_model.rotation.cast<float>();
      Eigen::Vector3f n;
      if (options.smooth_normals && model.normals.size() == model.vertices.size()) {
        n = r * (b[0] * model.normals[face[0]] + b[1] * model.normals[face[1]] +
                 b[2] * model.normals[face[2]]);
      } else {
        n = r * (model.vertices[face[1]] - model.vertices[face[0]])
                    .cross(model.vertices[face[2]] - model.vertices[face[0]]);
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

RenderResult render(const Intrinsics& intrinsics, const std::vector<RenderInstance>& instances,
                    const RenderOptions& options) {
  const bool record_surface = options.want_normals || options.want_colour;
  Rasterizer rasterizer(intrinsics, options, record_surface);
  for (size_t i = 0; i < instances.size(); ++i) {
    if (instances[i].model != nullptr) rasterizer.drawInstance(instances[i], static_cast<uint16_t>(i + 1));
  }
  GBuffer& g = rasterizer.gbuffer();
  RenderResult result;
  result.instance_id = g.instance;
  result.depth_mm = g.depth;
  result.depth_mm.setTo(0.0f, g.instance == 0);
  if (record_surface) shade(instances, options, g, &result);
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
