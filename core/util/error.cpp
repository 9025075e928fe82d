#include "util/error.h"

namespace lchf {
namespace {

std::string composeMessage(const std::filesystem::path& file, const std::string& entry,
                           const std::string& problem) {
  std::string message = file.string();
  if (!entry.empty()) message += ": " + entry;
  message += ": " + problem;
  return message;
}

}  // namespace

const char* errorKindName(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::kMissingFile: return "missing file";
    case ErrorKind::kUnreadable: return "unreadable";
    case ErrorKind::kMalformedJson: return "malformed JSON";
    case ErrorKind::kWrongType: return "wrong type";
    case ErrorKind::kWrongCount: return "wrong count";
    case ErrorKind::kMissingField: return "missing field";
    case ErrorKind::kInvalidValue: return "invalid value";
    case ErrorKind::kNotARotation: return "not a rotation";
    case ErrorKind::kNonFinite: return "not finite";
    case ErrorKind::kBadImage: return "bad image";
    case ErrorKind::kBadModel: return "bad model";
    case ErrorKind::kWriteFailed: return "write failed";
  }
  return "error";
}

DataError::DataError(ErrorKind kind, std::filesystem::path file, std::string entry,
                     std::string problem)
    : std::runtime_error(composeMessage(file, entry, problem)),
      kind_(kind),
      file_(std::move(file)),
      entry_(std::move(entry)),
      problem_(std::move(problem)) {}

}  // namespace lchf
