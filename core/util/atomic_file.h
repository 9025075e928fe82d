#pragma once
// Atomic file writing: the content goes to a temporary file in the same folder, is flushed to
// disk, and only then renamed over the target. A crash or a full disk never leaves half a file,
// and an existing file stays intact until the new one is complete.
#include <cstddef>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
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

// A whole file's bytes in a buffer of their size that is not zero-filled before the read (a
// std::string is), from 4 MB on in huge pages (util/huge_page_allocator.h): for the large files
// every run reads, the forests (3-8 MB each; zero-filling and faulting in the 50 MB of 8 of
// them was a third of `lchf detect`'s start-up).
class FileBytes {
 public:
  std::string_view view() const { return {data_.get(), size_}; }

 private:
  friend FileBytes readFileBytes(const std::filesystem::path& path);
  struct Release {
    size_t capacity;  // (no initialiser: it would keep Release from being default-constructible here)
    void operator()(char* p) const;
  };
  std::unique_ptr<char, Release> data_;
  size_t size_ = 0;
};

// What readFile reads, with the same errors (readFile is this, copied into a string).
FileBytes readFileBytes(const std::filesystem::path& path);

}  // namespace lchf
