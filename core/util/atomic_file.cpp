#include "util/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include "util/error.h"
#include "util/huge_page_allocator.h"

namespace lchf {
namespace fs = std::filesystem;
namespace {

fs::path temporaryPathFor(const fs::path& path) {
  // Unique per process and call, so two writers in one process never share a temporary file.
  static std::atomic<unsigned> counter{0};
  return path.parent_path() / (".tmp." + path.filename().string() + "." +
                               std::to_string(::getpid()) + "." + std::to_string(counter++));
}

void ensureParentExists(const fs::path& path) {
  const fs::path parent = path.parent_path();
  if (parent.empty()) return;
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec) {
    throw DataError(ErrorKind::kWriteFailed, path, "",
                    "cannot create folder " + parent.string() + ": " + ec.message());
  }
}

// fsync so that the rename cannot become visible before the data reach the disk.
bool syncFile(const fs::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) return false;
  const bool ok = ::fsync(fd) == 0;
  ::close(fd);
  return ok;
}

void commitTemporary(const fs::path& tmp, const fs::path& path) {
  if (!syncFile(tmp)) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw DataError(ErrorKind::kWriteFailed, path, "", "cannot flush the temporary file");
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw DataError(ErrorKind::kWriteFailed, path, "", "cannot rename into place: " + ec.message());
  }
}

}  // namespace

void writeFileAtomically(const fs::path& path, std::string_view bytes) {
  writeFileAtomicallyWith(path, [&](const fs::path& tmp) {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.flush();
    return static_cast<bool>(out);
  });
}

void writeFileAtomicallyWith(const fs::path& path,
                             const std::function<bool(const fs::path&)>& write_to) {
  ensureParentExists(path);
  const fs::path tmp = temporaryPathFor(path);
  bool ok = false;
  try {
    ok = write_to(tmp);
  } catch (...) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw;
  }
  if (!ok) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw DataError(ErrorKind::kWriteFailed, path, "", std::string("cannot write: ") +
                                                           std::strerror(errno));
  }
  commitTemporary(tmp, path);
}

std::string readFile(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw DataError(ErrorKind::kMissingFile, path, "", "file not found");
  if (fs::is_directory(path, ec)) {
    throw DataError(ErrorKind::kUnreadable, path, "", "is a folder, not a file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw DataError(ErrorKind::kUnreadable, path, "", "cannot open for reading");
  // One read into a string of the file's size: streaming into an ostringstream grew and copied
  // its buffer and then copied it once more (the 8 forests of a frame, 50 MB: 0.2 s of reading).
  // A file that changes size meanwhile is read to its end all the same.
  const auto size = fs::file_size(path, ec);
  std::string content;
  if (!ec) {
    content.resize(static_cast<size_t>(size));
    in.read(content.data(), static_cast<std::streamsize>(content.size()));
    content.resize(static_cast<size_t>(in.gcount()));
  }
  if (in.bad()) throw DataError(ErrorKind::kUnreadable, path, "", "read error");
  if (in) {  // not at its end yet (grew, or a size the file system does not know)
    std::ostringstream rest;
    rest << in.rdbuf();
    if (in.bad()) throw DataError(ErrorKind::kUnreadable, path, "", "read error");
    content += rest.str();
  }
  return content;
}

void FileBytes::Release::operator()(char* p) const { HugePageAllocator<char>().deallocate(p, capacity); }

FileBytes readFileBytes(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw DataError(ErrorKind::kMissingFile, path, "", "file not found");
  if (fs::is_directory(path, ec)) throw DataError(ErrorKind::kUnreadable, path, "", "is a folder, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw DataError(ErrorKind::kUnreadable, path, "", "cannot open for reading");
  const auto size = fs::file_size(path, ec);
  FileBytes bytes;
  if (!ec && size > 0) {
    const size_t capacity = static_cast<size_t>(size);
    bytes.data_ = std::unique_ptr<char, FileBytes::Release>(HugePageAllocator<char>().allocate(capacity), FileBytes::Release{capacity});
    in.read(bytes.data_.get(), static_cast<std::streamsize>(capacity));
    bytes.size_ = static_cast<size_t>(in.gcount());
  }
  if (in.bad()) throw DataError(ErrorKind::kUnreadable, path, "", "read error");
  if (ec || (in && in.peek() != std::char_traits<char>::eof())) {
    // A size the file system does not know, or a file that grew meanwhile: read as readFile does.
    const std::string text = readFile(path);
    FileBytes whole;
    if (!text.empty()) {
      whole.data_ = std::unique_ptr<char, FileBytes::Release>(HugePageAllocator<char>().allocate(text.size()), FileBytes::Release{text.size()});
      std::memcpy(whole.data_.get(), text.data(), text.size());
      whole.size_ = text.size();
    }
    return whole;
  }
  return bytes;
}

}  // namespace lchf
