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
  const FileBytes bytes = readFileBytes(path);
  return std::string(bytes.view());
}

void FileBytes::Release::operator()(char* p) const { HugePageAllocator<char>().deallocate(p, capacity); }

FileBytes readFileBytes(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw DataError(ErrorKind::kMissingFile, path, "", "file not found");
  if (fs::is_directory(path, ec)) throw DataError(ErrorKind::kUnreadable, path, "", "is a folder, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw DataError(ErrorKind::kUnreadable, path, "", "cannot open for reading");
  auto buffer = [](size_t size) {
    return std::unique_ptr<char, FileBytes::Release>(HugePageAllocator<char>().allocate(size), FileBytes::Release{size});
  };
  // One read of the file's size (streaming it into an ostringstream, as readFile did, grew and
  // copied the buffer and then copied it once more).
  const auto size = fs::file_size(path, ec);
  FileBytes bytes;
  if (!ec && size > 0) {
    bytes.data_ = buffer(static_cast<size_t>(size));
    in.read(bytes.data_.get(), static_cast<std::streamsize>(size));
    bytes.size_ = static_cast<size_t>(in.gcount());
  }
  if (in.bad()) throw DataError(ErrorKind::kUnreadable, path, "", "read error");
  if (ec || (in && in.peek() != std::char_traits<char>::eof())) {
    // A size the file system does not know, or a file that grew meanwhile: the rest streamed,
    // and the whole into a buffer of its size.
    std::ostringstream rest;
    rest << in.rdbuf();
    if (in.bad()) throw DataError(ErrorKind::kUnreadable, path, "", "read error");
    const std::string tail = rest.str();
    FileBytes whole;
    whole.size_ = bytes.size_ + tail.size();
    if (whole.size_ > 0) {
      whole.data_ = buffer(whole.size_);
      if (bytes.size_ > 0) std::memcpy(whole.data_.get(), bytes.data_.get(), bytes.size_);
      if (!tail.empty()) std::memcpy(whole.data_.get() + bytes.size_, tail.data(), tail.size());
    }
    return whole;
  }
  return bytes;
}

}  // namespace lchf
