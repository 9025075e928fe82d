#pragma once
// The one error type for bad input: it names the file, the entry inside it and the problem, so
// that the CLI and the studio can show it as it is ("scene_gt.json: '3'[1].cam_R_m2c: ...").
#include <filesystem>
#include <stdexcept>
#include <string>

namespace lchf {

enum class ErrorKind {
  kMissingFile,    // a file or folder that must exist does not
  kUnreadable,     // exists but cannot be read (permissions, I/O error, truncated)
  kMalformedJson,  // the JSON parser rejected the text
  kWrongType,      // a field has the wrong JSON type (string instead of number, ...)
  kWrongCount,     // an array has the wrong number of elements
  kMissingField,   // a required field is absent
  kInvalidValue,   // a value is out of its allowed range (negative diameter, zero focal, ...)
  kNotARotation,   // a 3x3 matrix that is not orthonormal with determinant +1
  kNonFinite,      // NaN or infinity where a finite number is required
  kBadImage,       // wrong image type, channel count or size
  kBadModel,       // mesh file that assimp cannot read, or a mesh with no faces
  kWriteFailed,    // a file could not be written
};

const char* errorKindName(ErrorKind kind);

class DataError : public std::runtime_error {
 public:
  DataError(ErrorKind kind, std::filesystem::path file, std::string entry, std::string problem);

  ErrorKind kind() const { return kind_; }
  const std::filesystem::path& file() const { return file_; }
  // Where inside the file, e.g. "'12'[0].cam_t_m2c"; empty when the whole file is at fault.
  const std::string& entry() const { return entry_; }
  const std::string& problem() const { return problem_; }

 private:
  ErrorKind kind_;
  std::filesystem::path file_;
  std::string entry_;
  std::string problem_;
};

}  // namespace lchf
