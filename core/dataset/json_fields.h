#pragma once
// Typed access to JSON fields that names the file and entry on every failure. Hand-written
// because nlohmann-json's own exceptions say "type must be number" without saying where.
#include <Eigen/Core>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "util/error.h"

namespace lchf::json_fields {

using nlohmann::json;

// Parses a JSON file; kMissingFile / kMalformedJson (with the parser's line and column).
json parseFile(const std::filesystem::path& path);

// A location in a JSON document, used to build the entry name of errors: '12'[0].cam_K.
class Cursor {
 public:
  Cursor(const std::filesystem::path& file, const json& node, std::string entry = "")
      : file_(&file), node_(&node), entry_(std::move(entry)) {}

  const json& node() const { return *node_; }
  const std::string& entry() const { return entry_; }
  const std::filesystem::path& file() const { return *file_; }

  bool has(const std::string& key) const;
  Cursor field(const std::string& key) const;  // kMissingField if absent; node must be an object
  Cursor element(size_t index) const;          // node must be an array

  void requireObject() const;
  void requireArray() const;
  size_t arraySize() const;

  double number() const;  // finite number (kWrongType / kNonFinite)
  double positiveNumber() const;
  long integer() const;   // a number with no fractional part
  std::vector<double> numbers(size_t expected_count) const;  // kWrongCount on mismatch
  Eigen::Matrix3d matrix3RowMajor() const;
  Eigen::Matrix3d rotation() const;  // kNotARotation unless orthonormal with det +1
  Eigen::Vector3d vector3() const;

  [[noreturn]] void fail(ErrorKind kind, const std::string& problem) const;

 private:
  const std::filesystem::path* file_;
  const json* node_;
  std::string entry_;
};

// BOP keys are decimal integers as strings ("12"); kInvalidValue otherwise.
int parseIdKey(const std::filesystem::path& file, const std::string& key);

// Writes `value` atomically, pretty-printed.
void writeJsonAtomically(const std::filesystem::path& path, const json& value);

json matrixToJsonRowMajor(const Eigen::Matrix3d& m);
json vectorToJson(const Eigen::Vector3d& v);

}  // namespace lchf::json_fields
