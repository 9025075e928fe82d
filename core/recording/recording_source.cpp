#include "recording/recording_source.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "util/atomic_file.h"
#include "util/error.h"

namespace lchf::recording {
namespace fs = std::filesystem;
namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

bool hasExtension(const fs::path& p, std::initializer_list<const char*> extensions) {
  const std::string ext = lower(p.extension().string());
  return std::any_of(extensions.begin(), extensions.end(), [&](const char* e) { return ext == e; });
}

bool isColourFile(const fs::path& p) { return hasExtension(p, {".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff"}); }
bool isDepthFile(const fs::path& p) { return hasExtension(p, {".png", ".tif", ".tiff"}); }

// "frame10" after "frame9": runs of digits compare as numbers, the rest as text.
bool naturalLess(const std::string& a, const std::string& b) {
  size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (std::isdigit(static_cast<unsigned char>(a[i])) && std::isdigit(static_cast<unsigned char>(b[j]))) {
      size_t ie = i, je = j;
      while (ie < a.size() && std::isdigit(static_cast<unsigned char>(a[ie]))) ++ie;
      while (je < b.size() && std::isdigit(static_cast<unsigned char>(b[je]))) ++je;
      std::string da = a.substr(i, ie - i), db = b.substr(j, je - j);
      da.erase(0, std::min(da.find_first_not_of('0'), da.size()));
      db.erase(0, std::min(db.find_first_not_of('0'), db.size()));
      if (da.size() != db.size()) return da.size() < db.size();
      if (da != db) return da < db;
      i = ie, j = je;
      continue;
    }
    if (a[i] != b[j]) return a[i] < b[j];
    ++i, ++j;
  }
  return a.size() - i < b.size() - j;
}

struct Stamped {
  double time = 0.0;
  fs::path file;     // absolute
  std::string name;  // as listed
};

// A TUM list: "timestamp file" per line, '#' comments, blank lines allowed.
std::vector<Stamped> readTumList(const fs::path& list) {
  const std::string text = readFile(list);
  std::istringstream lines(text);
  std::string line;
  std::vector<Stamped> out;
  int number = 0;
  while (std::getline(lines, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const size_t first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream fields(line);
    std::string stamp, file;
    fields >> stamp >> file;
    const std::string entry = "line " + std::to_string(number);
    if (file.empty()) throw DataError(ErrorKind::kInvalidValue, list, entry, "expected 'timestamp file', got '" + line.substr(0, 80) + "'");
    double time = 0.0;
    size_t used = 0;
    try {
      time = std::stod(stamp, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != stamp.size() || !std::isfinite(time))
      throw DataError(ErrorKind::kInvalidValue, list, entry, "timestamp '" + stamp.substr(0, 40) + "' is not a number");
    out.push_back({time, list.parent_path() / file, file});
  }
  std::stable_sort(out.begin(), out.end(), [](const Stamped& a, const Stamped& b) { return a.time < b.time; });
  return out;
}

RecordingListing listTum(const fs::path& dir, const ListingOptions& options) {
  const std::vector<Stamped> colour = readTumList(dir / "rgb.txt");
  const std::vector<Stamped> depth = readTumList(dir / "depth.txt");
  const double tolerance = options.max_time_difference_s;
  // Every pair within the tolerance, the closest first; each image joins one pair at most.
  struct Match {
    double gap;
    size_t c, d;
  };
  std::vector<Match> matches;
  size_t first_depth = 0;
  for (size_t c = 0; c < colour.size(); ++c) {
    while (first_depth < depth.size() && depth[first_depth].time < colour[c].time - tolerance) ++first_depth;
    for (size_t d = first_depth; d < depth.size() && depth[d].time <= colour[c].time + tolerance; ++d)
      matches.push_back({std::abs(depth[d].time - colour[c].time), c, d});
  }
  std::stable_sort(matches.begin(), matches.end(), [](const Match& a, const Match& b) { return a.gap < b.gap; });
  std::vector<long> depth_of(colour.size(), -1);
  std::vector<char> depth_used(depth.size(), 0);
  for (const Match& m : matches) {
    if (depth_of[m.c] >= 0 || depth_used[m.d]) continue;
    depth_of[m.c] = static_cast<long>(m.d);
    depth_used[m.d] = 1;
  }
  RecordingListing listing;
  listing.layout = "tum";
  char gap[32];
  std::snprintf(gap, sizeof gap, "%.3f s", tolerance);
  for (size_t c = 0; c < colour.size(); ++c) {
    if (depth_of[c] < 0) {
      listing.unpaired.push_back(colour[c].name + ": no depth image within " + gap);
      continue;
    }
    listing.frames.push_back({colour[c].name, colour[c].file, depth[depth_of[c]].file, colour[c].time});
  }
  for (size_t d = 0; d < depth.size(); ++d) {
    if (!depth_used[d]) listing.unpaired.push_back(depth[d].name + ": no colour image within " + gap);
  }
  if (listing.frames.empty())
    throw DataError(ErrorKind::kInvalidValue, dir / "rgb.txt", "",
                    "no colour image has a depth image (depth.txt) within " + std::string(gap));
  return listing;
}

// The images of one folder by file stem.
std::map<std::string, fs::path> imagesByStem(const fs::path& dir, bool (*accept)(const fs::path&)) {
  std::map<std::string, fs::path> out;
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    if (e.is_regular_file(ec) && accept(e.path())) out.emplace(e.path().stem().string(), e.path());
  }
  if (ec) throw DataError(ErrorKind::kUnreadable, dir, "", ec.message());
  return out;
}

RecordingListing listFolders(const fs::path& colour_dir, const fs::path& depth_dir) {
  const std::map<std::string, fs::path> colour = imagesByStem(colour_dir, isColourFile);
  const std::map<std::string, fs::path> depth = imagesByStem(depth_dir, isDepthFile);
  RecordingListing listing;
  listing.layout = "folders";
  std::vector<std::string> stems;
  for (const auto& [stem, path] : colour) {
    if (depth.count(stem)) stems.push_back(stem);
    else listing.unpaired.push_back(colour_dir.filename().string() + "/" + path.filename().string() + ": no depth image of that name");
  }
  for (const auto& [stem, path] : depth) {
    if (!colour.count(stem))
      listing.unpaired.push_back(depth_dir.filename().string() + "/" + path.filename().string() + ": no colour image of that name");
  }
  std::sort(stems.begin(), stems.end(), naturalLess);
  for (const std::string& stem : stems) {
    const fs::path& c = colour.at(stem);
    listing.frames.push_back({colour_dir.filename().string() + "/" + c.filename().string(), c, depth.at(stem), std::nullopt});
  }
  if (listing.frames.empty())
    throw DataError(ErrorKind::kMissingFile, colour_dir, "",
                    "no colour image has a depth image of the same name in " + depth_dir.string());
  return listing;
}

}  // namespace

RecordingListing listRecording(const std::vector<fs::path>& sources, const ListingOptions& options) {
  if (!(options.max_time_difference_s >= 0.0))
    throw std::invalid_argument("max_time_difference_s: must be 0 or more");
  std::error_code ec;
  if (sources.size() == 2) {
    for (const fs::path& p : sources) {
      if (!fs::is_regular_file(p, ec)) throw DataError(ErrorKind::kMissingFile, p, "", "no such file");
    }
    RecordingListing listing;
    listing.layout = "pair";
    listing.frames.push_back({sources[0].filename().string(), sources[0], sources[1], std::nullopt});
    return listing;
  }
  if (sources.size() != 1) throw std::invalid_argument("give one recording folder, or a colour and a depth file");
  const fs::path& dir = sources[0];
  if (!fs::exists(dir, ec)) throw DataError(ErrorKind::kMissingFile, dir, "", "no such file or folder");
  if (!fs::is_directory(dir, ec))
    throw DataError(ErrorKind::kInvalidValue, dir, "", "a single file is not a recording: give a folder, or a colour and a depth file");
  if (fs::exists(dir / "rgb.txt", ec) || fs::exists(dir / "depth.txt", ec)) {
    for (const char* list : {"rgb.txt", "depth.txt"}) {
      if (!fs::exists(dir / list, ec))
        throw DataError(ErrorKind::kMissingFile, dir / list, "", "a TUM recording needs both rgb.txt and depth.txt");
    }
    return listTum(dir, options);
  }
  if (fs::is_directory(dir / "depth", ec)) {
    for (const char* name : {"color", "rgb", "colour"}) {
      if (fs::is_directory(dir / name, ec)) return listFolders(dir / name, dir / "depth");
    }
  }
  throw DataError(ErrorKind::kMissingFile, dir, "",
                  "not a recording: expected rgb.txt and depth.txt (TUM), or the folders color/ (or rgb/) and depth/");
}

}  // namespace lchf::recording
