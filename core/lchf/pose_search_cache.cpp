#include "lchf/pose_search_cache.h"

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string>

#include "util/atomic_file.h"
#include "util/error.h"

namespace lchf::detector {

namespace {

// Bump the last character whenever buildPoseSearchTable changes what it computes: a table of
// the old code would otherwise load as valid.
constexpr char kMagic[8] = {'L', 'C', 'H', 'F', 'P', 'S', 'T', '1'};

// What the table depends on besides the mesh: a cached table built with other defaults is stale.
uint64_t optionsKey() {
  const PoseSearchOptions o;
  return static_cast<uint64_t>(o.view_level) | static_cast<uint64_t>(o.coarse_view_level) << 8 |
         static_cast<uint64_t>(o.fine_points) << 16;
}

uint64_t fnv1a(const char* data, size_t size) {
  uint64_t h = 1469598103934665603ull;
  for (size_t i = 0; i < size; ++i) h = (h ^ static_cast<unsigned char>(data[i])) * 1099511628211ull;
  return h;
}

class Writer {
 public:
  template <typename T>
  void put(const T& v) { bytes_.append(reinterpret_cast<const char*>(&v), sizeof(T)); }
  void points(const std::vector<Eigen::Vector3f>& p) {
    put(static_cast<uint64_t>(p.size()));
    for (const auto& v : p) put(v.x()), put(v.y()), put(v.z());
  }
  std::string& bytes() { return bytes_; }

 private:
  std::string bytes_;
};

class Reader {
 public:
  Reader(std::string_view bytes, size_t end) : bytes_(bytes), end_(end) {}
  template <typename T>
  bool get(T* v) {
    if (end_ - pos_ < sizeof(T)) return false;
    std::memcpy(v, bytes_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return true;
  }
  bool finite(float* v) { return get(v) && std::isfinite(*v); }
  bool points(std::vector<Eigen::Vector3f>* p) {
    uint64_t n = 0;
    if (!get(&n) || n > (end_ - pos_) / (3 * sizeof(float))) return false;  // more than the file holds
    p->resize(n);
    for (auto& v : *p)
      if (!finite(&v.x()) || !finite(&v.y()) || !finite(&v.z())) return false;
    return true;
  }
  bool done() const { return pos_ == end_; }

 private:
  std::string_view bytes_;
  size_t end_, pos_ = 0;
};

}  // namespace

std::filesystem::path poseSearchCacheDir() {
  if (const char* dir = std::getenv("LCHF_CACHE_DIR"); dir != nullptr && *dir != '\0') return dir;
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg != nullptr && *xdg != '\0') return std::filesystem::path(xdg) / "lchf";
  if (const char* home = std::getenv("HOME"); home != nullptr && *home != '\0') return std::filesystem::path(home) / ".cache" / "lchf";
  return {};
}

std::string fingerprintHex(uint64_t mesh_fingerprint) {
  char text[32];
  std::snprintf(text, sizeof(text), "%016llx", static_cast<unsigned long long>(mesh_fingerprint));
  return text;
}

std::filesystem::path poseSearchCacheFile(const std::filesystem::path& dir, uint64_t mesh_fingerprint) {
  return dir / "pose-search" / (fingerprintHex(mesh_fingerprint) + ".table");
}

void savePoseSearchTable(const std::filesystem::path& path, const PoseSearchTable& table, uint64_t mesh_fingerprint) {
  Writer w;
  w.bytes().append(kMagic, sizeof(kMagic));
  w.put(mesh_fingerprint), w.put(optionsKey());
  w.put(static_cast<uint64_t>(table.views.size())), w.put(static_cast<uint64_t>(table.coarse_views));
  w.put(table.centre_in_model.x()), w.put(table.centre_in_model.y()), w.put(table.centre_in_model.z());
  w.put(table.diameter_mm);
  for (const PoseSearchTable::View& v : table.views) {
    for (int i = 0; i < 9; ++i) w.put(v.cam_from_model(i / 3, i % 3));
    w.points(v.points), w.points(v.chroma), w.points(v.ring);
  }
  w.put(fnv1a(w.bytes().data(), w.bytes().size()));
  writeFileAtomically(path, w.bytes());
}

std::optional<PoseSearchTable> loadPoseSearchTable(const std::filesystem::path& path, uint64_t mesh_fingerprint) {
  FileBytes file;
  try {
    if (!std::filesystem::is_regular_file(path)) return std::nullopt;
    file = readFileBytes(path);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  const std::string_view bytes = file.view();
  if (bytes.size() < sizeof(kMagic) + sizeof(uint64_t) || std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) != 0) return std::nullopt;
  const size_t body = bytes.size() - sizeof(uint64_t);
  uint64_t checksum = 0;
  std::memcpy(&checksum, bytes.data() + body, sizeof(checksum));
  if (checksum != fnv1a(bytes.data(), body)) return std::nullopt;
  Reader r(bytes, body);
  char magic[sizeof(kMagic)];
  uint64_t fingerprint = 0, options = 0, views = 0, coarse = 0;
  PoseSearchTable table;
  for (char& c : magic) r.get(&c);
  if (!r.get(&fingerprint) || fingerprint != mesh_fingerprint || !r.get(&options) || options != optionsKey()) return std::nullopt;
  if (!r.get(&views) || !r.get(&coarse) || coarse > views || views > 100000) return std::nullopt;
  if (!r.finite(&table.centre_in_model.x()) || !r.finite(&table.centre_in_model.y()) || !r.finite(&table.centre_in_model.z()) ||
      !r.get(&table.diameter_mm) || !(table.diameter_mm > 0.0 && std::isfinite(table.diameter_mm)))
    return std::nullopt;
  table.coarse_views = coarse;
  table.views.resize(views);
  for (PoseSearchTable::View& v : table.views) {
    for (int i = 0; i < 9; ++i)
      if (!r.finite(&v.cam_from_model(i / 3, i % 3))) return std::nullopt;
    if (!r.points(&v.points) || !r.points(&v.chroma) || !r.points(&v.ring) || v.chroma.size() != v.points.size())
      return std::nullopt;
  }
  if (!r.done()) return std::nullopt;
  return table;
}

}  // namespace lchf::detector
