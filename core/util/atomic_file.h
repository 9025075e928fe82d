#pragma once
// Atomic file writing: the content goes to a temporary file in the same folder, is flushed to
// disk, and only then renamed over the target. A crash or a full disk never leaves half a file,
// and an existing file stays intact until the new one is complete.
#include <filesystem>
#include <functional>
#include <string_view>

namespace lchf {

// Writes `bytes` to `path` atomically. Creates missing parent folders. Throws DataError
// (kWriteFailed) naming the file on any failure; the temporary file is removed then.
void writeFileAtomically(const std::filesystem::path& path, std::string_view bytes);

// For writers that need a file name (OpenCV's imwrite): `write_to` is called with the path of a
// temporary file beside `path` and must return true on success; the result is then renamed.
void writeFileAtomicallyWith(const std::filesystem::path& path,
                             const std::function<bool(const std::filesystem::path&)>& write_to);

// Reads a whole file; throws DataError (kMissingFile / kUnreadable).
std::string readFile(const std::filesystem::path& path);

}  // namespace lchf
