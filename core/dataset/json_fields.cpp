#include "dataset/json_fields.h"

#include <charconv>
#include <cmath>
#include <set>
#include <vector>

#include "geometry/rigid3d.h"
#include "util/atomic_file.h"

namespace lchf::json_fields {
namespace {

const char* typeName(const json& node) { return node.type_name(); }

}  // namespace

json parseFile(const std::filesystem::path& path) {
  const std::string text = readFile(path);
  // The JSON text allows a key twice in one object and nlohmann keeps the last silently; a file
  // that says two things is refused instead. Keys of the objects open at each depth.
  std::vector<std::set<std::string>> open_objects;
  std::string duplicate;
  const json::parser_callback_t no_duplicate_keys = [&](int, json::parse_event_t event, json& parsed) {
    if (event == json::parse_event_t::object_start) {
      open_objects.emplace_back();
    } else if (event == json::parse_event_t::object_end) {
      if (!open_objects.empty()) open_objects.pop_back();
    } else if (event == json::parse_event_t::key && !open_objects.empty() && duplicate.empty()) {
      const std::string key = parsed.get<std::string>();
      if (!open_objects.back().insert(key).second) duplicate = key;
    }
    return true;
  };
  try {
    json root = json::parse(text, no_duplicate_keys);
    if (!duplicate.empty()) {
      throw DataError(ErrorKind::kInvalidValue, path, "'" + duplicate.substr(0, 64) + "'", "key appears twice in one object");
    }
    return root;
  } catch (const json::parse_error& e) {
    throw DataError(ErrorKind::kMalformedJson, path, "", e.what());
  } catch (const json::out_of_range& e) {
    // nlohmann reports numbers beyond double range (1e999) while parsing.
    throw DataError(ErrorKind::kNonFinite, path, "", e.what());
  } catch (const json::exception& e) {
    throw DataError(ErrorKind::kMalformedJson, path, "", e.what());
  }
}

bool Cursor::has(const std::string& key) const {
  return node_->is_object() && node_->contains(key);
}

Cursor Cursor::field(const std::string& key) const {
  requireObject();
  const auto it = node_->find(key);
  const std::string child = entry_.empty() ? key : entry_ + "." + key;
  if (it == node_->end()) {
    throw DataError(ErrorKind::kMissingField, *file_, child, "required field is missing");
  }
  return Cursor(*file_, *it, child);
}

Cursor Cursor::element(size_t index) const {
  requireArray();
  if (index >= node_->size()) fail(ErrorKind::kWrongCount, "index out of range");
  return Cursor(*file_, (*node_)[index], entry_ + "[" + std::to_string(index) + "]");
}

void Cursor::requireObject() const {
  if (!node_->is_object()) {
    fail(ErrorKind::kWrongType, std::string("expected an object, got ") + typeName(*node_));
  }
}

void Cursor::requireArray() const {
  if (!node_->is_array()) {
    fail(ErrorKind::kWrongType, std::string("expected an array, got ") + typeName(*node_));
  }
}

size_t Cursor::arraySize() const {
  requireArray();
  return node_->size();
}

double Cursor::number() const {
  if (node_->is_null()) fail(ErrorKind::kNonFinite, "null where a number is required (NaN?)");
  if (!node_->is_number()) {
    fail(ErrorKind::kWrongType, std::string("expected a number, got ") + typeName(*node_));
  }
  const double value = node_->get<double>();
  if (!std::isfinite(value)) fail(ErrorKind::kNonFinite, "number is not finite");
  return value;
}

double Cursor::positiveNumber() const {
  const double value = number();
  if (value <= 0.0) fail(ErrorKind::kInvalidValue, "must be positive, got " + std::to_string(value));
  return value;
}

long Cursor::integer() const {
  const double value = number();
  if (std::floor(value) != value) {
    fail(ErrorKind::kWrongType, "expected an integer, got " + std::to_string(value));
  }
  // Beyond 2^53 doubles are not every integer, and beyond long's range the cast is undefined.
  if (!(std::abs(value) <= 9007199254740992.0)) {
    fail(ErrorKind::kInvalidValue, "integer out of range: " + std::to_string(value));
  }
  return static_cast<long>(value);
}

std::vector<double> Cursor::numbers(size_t expected_count) const {
  const size_t count = arraySize();
  if (count != expected_count) {
    fail(ErrorKind::kWrongCount, "expected " + std::to_string(expected_count) + " numbers, got " +
                                     std::to_string(count));
  }
  std::vector<double> values(count);
  for (size_t i = 0; i < count; ++i) values[i] = element(i).number();
  return values;
}

Eigen::Matrix3d Cursor::matrix3RowMajor() const {
  const std::vector<double> v = numbers(9);
  Eigen::Matrix3d m;
  m << v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8];
  return m;
}

Eigen::Matrix3d Cursor::rotation() const {
  const Eigen::Matrix3d m = matrix3RowMajor();
  const RotationCheck check = checkRotation(m);
  if (!check.isRotation(kStoredRotationTolerance)) {
    fail(ErrorKind::kNotARotation,
         "not a rotation matrix (max |R^T R - I| = " + std::to_string(check.orthogonality_error) +
             ", det = " + std::to_string(check.determinant) + ")");
  }
  return nearestRotation(m);
}

Eigen::Vector3d Cursor::vector3() const {
  const std::vector<double> v = numbers(3);
  return {v[0], v[1], v[2]};
}

void Cursor::fail(ErrorKind kind, const std::string& problem) const {
  throw DataError(kind, *file_, entry_, problem);
}

int parseIdKey(const std::filesystem::path& file, const std::string& key) {
  int id = 0;
  const auto [end, ec] = std::from_chars(key.data(), key.data() + key.size(), id);
  if (ec != std::errc() || end != key.data() + key.size() || id < 0) {
    throw DataError(ErrorKind::kInvalidValue, file, "'" + key + "'",
                    "key is not a non-negative integer id");
  }
  return id;
}

void writeJsonAtomically(const std::filesystem::path& path, const json& value) {
  writeFileAtomically(path, value.dump(2) + "\n");
}

json matrixToJsonRowMajor(const Eigen::Matrix3d& m) {
  json out = json::array();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out.push_back(m(r, c));
  return out;
}

json vectorToJson(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

}  // namespace lchf::json_fields
