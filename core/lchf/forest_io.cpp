#include "lchf/forest_io.h"

#include <cmath>

#include <array>
#include <cstring>
#include <string>

#include <tbb/parallel_for.h>
#include <zlib.h>

#include "util/atomic_file.h"
#include "util/error.h"

namespace lchf::detector {
namespace {

constexpr char kMagic[8] = {'L', 'C', 'H', 'F', 'F', 'R', 'S', 'T'};
constexpr size_t kHeaderSize = 24;

class Writer {
 public:
  template <typename T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    bytes.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  void putString(const std::string& s) {
    put<uint32_t>(static_cast<uint32_t>(s.size()));
    bytes.append(s);
  }
  std::string bytes;
};

class Reader {
 public:
  Reader(const std::filesystem::path& path, std::string_view bytes, size_t offset)
      : path_(path), bytes_(bytes), offset_(offset) {}
  template <typename T>
  T get(const char* what) {
    static_assert(std::is_trivially_copyable_v<T>);
    if (offset_ + sizeof(T) > bytes_.size()) fail(std::string("truncated while reading ") + what);
    T v;
    std::memcpy(&v, bytes_.data() + offset_, sizeof(T));
    offset_ += sizeof(T);
    return v;
  }
  // A count that must fit in what is left of the file (guards allocations on corrupt input).
  uint32_t count(const char* what, size_t min_bytes_each) {
    const uint32_t n = get<uint32_t>(what);
    if (static_cast<uint64_t>(n) * min_bytes_each > bytes_.size() - offset_) {
      fail(std::string("corrupt count of ") + what + " (" + std::to_string(n) + ")");
    }
    return n;
  }
  [[noreturn]] void fail(const std::string& problem) const {
    throw DataError(ErrorKind::kUnreadable, path_, "byte " + std::to_string(offset_), problem);
  }
  bool atEnd() const { return offset_ == bytes_.size(); }

 private:
  const std::filesystem::path& path_;
  std::string_view bytes_;
  size_t offset_;
};

void putVector3(Writer& w, const Eigen::Vector3f& v) {
  for (int i = 0; i < 3; ++i) w.put<float>(v[i]);
}
Eigen::Vector3f getVector3(Reader& r, const char* what) {
  Eigen::Vector3f v;
  for (int i = 0; i < 3; ++i) v[i] = r.get<float>(what);
  return v;
}

void putTemplate(Writer& w, const PatchTemplate& t) {
  w.put<uint32_t>(static_cast<uint32_t>(t.features.size()));
  for (const PatchFeature& f : t.features) {
    w.put<float>(f.dx_mm), w.put<float>(f.dy_mm), w.put<float>(f.dz_mm);
    w.put<uint8_t>(static_cast<uint8_t>(f.modality)), w.put<uint8_t>(f.bin);
  }
}
PatchTemplate getTemplate(Reader& r) {
  PatchTemplate t;
  const uint32_t n = r.count("template features", 14);
  t.features.resize(n);
  for (PatchFeature& f : t.features) {
    f.dx_mm = r.get<float>("feature"), f.dy_mm = r.get<float>("feature"), f.dz_mm = r.get<float>("feature");
    const uint8_t m = r.get<uint8_t>("feature modality");
    f.bin = r.get<uint8_t>("feature bin");
    if (m > 1 || f.bin >= kBins) r.fail("corrupt feature (modality " + std::to_string(m) + ", bin " + std::to_string(f.bin) + ")");
    f.modality = static_cast<Modality>(m);
  }
  return t;
}

std::string payloadOf(const Forest& f) {
  Writer w;
  w.put<int32_t>(f.obj_id);
  w.put<double>(f.diameter_mm);
  putVector3(w, f.centre_in_model);
  putVector3(w, f.bbox_min);
  putVector3(w, f.bbox_size);
  w.put<double>(f.patch_fraction);
  w.put<int64_t>(f.training_patches);
  // Parameters: patch, modalities, forest, training.
  w.put<double>(f.patch.side_mm), w.put<int32_t>(f.patch.gradient_features), w.put<int32_t>(f.patch.normal_features);
  w.put<double>(f.patch.z_check_mm), w.put<uint8_t>(static_cast<uint8_t>(f.patch.feature_set));
  w.put<double>(f.modalities.gradient_threshold), w.put<int32_t>(f.modalities.normal_step_px);
  w.put<double>(f.modalities.normal_max_jump_mm), w.put<int32_t>(f.modalities.spread_t);
  const ForestOptions& o = f.options;
  w.put<int32_t>(o.trees), w.put<int32_t>(o.max_depth), w.put<int32_t>(o.min_samples);
  w.put<int32_t>(o.candidate_templates), w.put<int32_t>(o.thresholds_per_template);
  w.put<double>(o.tree_subset_fraction), w.put<double>(o.mean_shift_bandwidth_mm);
  w.put<int32_t>(o.max_modes_per_leaf), w.put<uint64_t>(o.seed);
  w.put<int32_t>(f.training.viewpoints.level), w.put<uint8_t>(f.training.viewpoints.upper_hemisphere_only);
  w.put<uint32_t>(static_cast<uint32_t>(f.training.viewpoints.radii_mm.size()));
  for (double r : f.training.viewpoints.radii_mm) w.put<double>(r);
  w.put<int32_t>(f.training.viewpoints.in_plane_rotations), w.put<int32_t>(f.training.patch_stride_px);
  w.put<uint8_t>(f.training.simulate_sensor), w.put<uint64_t>(f.training.sensor_seed);  // since version 2
  w.put<int32_t>(f.background_frames);                                                // since version 3
  // Trees.
  w.put<uint32_t>(static_cast<uint32_t>(f.trees.size()));
  for (const Tree& t : f.trees) {
    w.put<uint32_t>(static_cast<uint32_t>(t.nodes.size()));
    for (const Node& n : t.nodes) {
      w.put<int32_t>(n.left), w.put<int32_t>(n.right), w.put<int32_t>(n.leaf), w.put<float>(n.tau);
      if (!n.isLeaf()) putTemplate(w, n.templ);
    }
    w.put<uint32_t>(static_cast<uint32_t>(t.leaves.size()));
    for (const Leaf& l : t.leaves) {
      w.put<uint32_t>(static_cast<uint32_t>(l.patch_indices.size()));
      for (uint32_t i : l.patch_indices) w.put<uint32_t>(i);
      w.put<uint32_t>(static_cast<uint32_t>(l.modes.size()));
      for (const VoteMode& m : l.modes) {
        putVector3(w, m.offset_in_ray);
        for (int i = 0; i < 4; ++i) w.put<float>(m.rotation_in_ray.coeffs()[i]);
        w.put<float>(m.weight);
      }
      for (uint64_t bits : l.chroma_cells) w.put<uint64_t>(bits);  // since version 3
      w.put<float>(l.background_prior), w.put<float>(l.colour_mismatch_prior);
    }
  }
  return w.bytes;
}

}  // namespace

uint32_t crc32(const void* data, size_t size) {
  // zlib's: the same CRC-32 (reflected 0xEDB88320, the usual pre and post inversion) as the
  // byte-wise table this replaced; 50 MB (8 forests, checked on every `lchf detect`) in 0.009 s
  // against the table's 0.116 s on these machines.
  return static_cast<uint32_t>(::crc32_z(::crc32_z(0L, Z_NULL, 0), static_cast<const Bytef*>(data), size));
}

void saveForest(const std::filesystem::path& path, const Forest& forest) {
  const std::string payload = payloadOf(forest);
  Writer header;
  header.bytes.append(kMagic, sizeof kMagic);
  header.put<uint32_t>(kForestFormatVersion);
  header.put<uint64_t>(payload.size());
  header.put<uint32_t>(crc32(payload.data(), payload.size()));
  writeFileAtomically(path, header.bytes + payload);
}

Forest loadForest(const std::filesystem::path& path) {
  const FileBytes file = readFileBytes(path);
  const std::string_view bytes = file.view();
  if (bytes.size() < kHeaderSize || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0) {
    throw DataError(ErrorKind::kUnreadable, path, "", "not an LCHF forest file (bad magic number)");
  }
  Reader header(path, bytes, sizeof kMagic);
  const uint32_t version = header.get<uint32_t>("version");
  if (version > kForestFormatVersion) {
    throw DataError(ErrorKind::kUnreadable, path, "", "forest format version " + std::to_string(version) +
                                                          " is newer than this program reads (" +
                                                          std::to_string(kForestFormatVersion) + "): update LCHF Studio");
  }
  if (version == 0) throw DataError(ErrorKind::kUnreadable, path, "", "invalid forest format version 0");
  const uint64_t size = header.get<uint64_t>("payload size");
  const uint32_t crc = header.get<uint32_t>("checksum");
  if (bytes.size() - kHeaderSize != size) {
    throw DataError(ErrorKind::kUnreadable, path, "", "truncated: the header promises " + std::to_string(size) +
                                                          " bytes of trees, the file holds " +
                                                          std::to_string(bytes.size() - kHeaderSize));
  }
  if (crc32(bytes.data() + kHeaderSize, size) != crc) {
    throw DataError(ErrorKind::kUnreadable, path, "", "corrupted: checksum mismatch");
  }
  Reader r(path, bytes, kHeaderSize);
  Forest f;
  f.obj_id = r.get<int32_t>("object id");
  f.diameter_mm = r.get<double>("diameter");
  f.centre_in_model = getVector3(r, "centre");
  f.bbox_min = getVector3(r, "bbox");
  f.bbox_size = getVector3(r, "bbox");
  f.patch_fraction = r.get<double>("patch fraction");
  f.training_patches = r.get<int64_t>("training patches");
  f.patch.side_mm = r.get<double>("patch"), f.patch.gradient_features = r.get<int32_t>("patch");
  f.patch.normal_features = r.get<int32_t>("patch"), f.patch.z_check_mm = r.get<double>("patch");
  const uint8_t set = r.get<uint8_t>("feature set");
  if (set > 2) r.fail("corrupt feature set");
  f.patch.feature_set = static_cast<FeatureSet>(set);
  f.modalities.gradient_threshold = r.get<double>("modalities"), f.modalities.normal_step_px = r.get<int32_t>("modalities");
  f.modalities.normal_max_jump_mm = r.get<double>("modalities"), f.modalities.spread_t = r.get<int32_t>("modalities");
  ForestOptions& o = f.options;
  o.trees = r.get<int32_t>("options"), o.max_depth = r.get<int32_t>("options"), o.min_samples = r.get<int32_t>("options");
  o.candidate_templates = r.get<int32_t>("options"), o.thresholds_per_template = r.get<int32_t>("options");
  o.tree_subset_fraction = r.get<double>("options"), o.mean_shift_bandwidth_mm = r.get<double>("options");
  o.max_modes_per_leaf = r.get<int32_t>("options"), o.seed = r.get<uint64_t>("options");
  f.training.viewpoints.level = r.get<int32_t>("viewpoints");
  f.training.viewpoints.upper_hemisphere_only = r.get<uint8_t>("viewpoints") != 0;
  f.training.viewpoints.radii_mm.resize(r.count("radii", 8));
  for (double& radius : f.training.viewpoints.radii_mm) radius = r.get<double>("radius");
  f.training.viewpoints.in_plane_rotations = r.get<int32_t>("viewpoints");
  f.training.patch_stride_px = r.get<int32_t>("stride");
  if (version >= 2) {
    f.training.simulate_sensor = r.get<uint8_t>("sensor") != 0;
    f.training.sensor_seed = r.get<uint64_t>("sensor");
  }
  if (version >= 3) {
    f.background_frames = r.get<int32_t>("background frames");
    if (f.background_frames < 0) r.fail("negative background frame count");
  }
  if (std::string e = f.patch.validate() + o.validate() + f.modalities.validate(); !e.empty()) r.fail("invalid parameters: " + e);
  // The geometry every vote and disc is computed from: finite, and of an object (0.1 mm to
  // 100 m), so no NaN or 1e300 reaches an integer cast in the detector.
  auto finiteIn = [](double v, double low, double high) { return std::isfinite(v) && v >= low && v <= high; };
  if (!finiteIn(f.diameter_mm, 0.1, 1e5)) r.fail("diameter " + std::to_string(f.diameter_mm) + " mm is not that of an object");
  for (int i = 0; i < 3; ++i) {
    if (!finiteIn(f.centre_in_model[i], -1e5, 1e5) || !finiteIn(f.bbox_min[i], -1e5, 1e5) ||
        !finiteIn(f.bbox_size[i], 0.0, 1e5)) {
      r.fail("non-finite or absurd centre or bounding box");
    }
  }
  f.trees.resize(r.count("trees", 8));
  if (f.trees.empty()) r.fail("a forest without trees");
  for (Tree& t : f.trees) {
    t.nodes.resize(r.count("nodes", 16));
    for (Node& n : t.nodes) {
      n.left = r.get<int32_t>("node"), n.right = r.get<int32_t>("node"), n.leaf = r.get<int32_t>("node");
      n.tau = r.get<float>("node");
      if (!std::isfinite(n.tau)) r.fail("non-finite split threshold");
      if (!n.isLeaf()) n.templ = getTemplate(r);
    }
    t.leaves.resize(r.count("leaves", 8));
    for (Leaf& l : t.leaves) {
      l.patch_indices.resize(r.count("leaf patches", 4));
      for (uint32_t& i : l.patch_indices) i = r.get<uint32_t>("leaf patch");
      l.modes.resize(r.count("leaf modes", 32));
      for (VoteMode& m : l.modes) {
        m.offset_in_ray = getVector3(r, "mode");
        for (int i = 0; i < 4; ++i) m.rotation_in_ray.coeffs()[i] = r.get<float>("mode");
        m.weight = r.get<float>("mode");
        bool finite = std::isfinite(m.weight) && m.offset_in_ray.allFinite();
        for (int i = 0; i < 4; ++i) finite &= std::isfinite(m.rotation_in_ray.coeffs()[i]);
        if (!finite) r.fail("non-finite vote (offset, rotation or weight)");
      }
      if (version >= 3) {
        for (uint64_t& bits : l.chroma_cells) bits = r.get<uint64_t>("leaf colours");
        l.background_prior = r.get<float>("leaf prior"), l.colour_mismatch_prior = r.get<float>("leaf prior");
        for (float prior : {l.background_prior, l.colour_mismatch_prior})
          if (!(prior >= 0.0f && prior <= 1.0f)) r.fail("leaf background prior outside [0, 1]");
      }
    }
    // Structure check: children and leaves in range, so descending can never run away.
    const int nodes = static_cast<int>(t.nodes.size()), leaves = static_cast<int>(t.leaves.size());
    if (nodes == 0) r.fail("tree without nodes");
    for (int i = 0; i < nodes; ++i) {
      const Node& n = t.nodes[i];
      if (n.isLeaf() ? n.leaf >= leaves : (n.left <= i || n.right <= i || n.left >= nodes || n.right >= nodes)) {
        r.fail("corrupt tree structure at node " + std::to_string(i));
      }
    }
  }
  if (!r.atEnd()) r.fail("trailing bytes after the last tree");
  return f;
}

std::vector<std::shared_ptr<const Forest>> loadForests(const std::vector<std::string>& paths) {
  std::vector<std::shared_ptr<const Forest>> forests(paths.size());
  tbb::parallel_for(size_t(0), paths.size(), [&](size_t i) { forests[i] = std::make_shared<const Forest>(loadForest(paths[i])); });
  return forests;
}

}  // namespace lchf::detector
