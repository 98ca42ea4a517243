#include "icedem/io/atomic_file.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <system_error>

namespace icedem {

namespace {

std::string error_text(int err) { return std::generic_category().message(err); }

// Removes the temporary file unless the write succeeded.
struct TmpGuard {
  std::filesystem::path path;
  bool done = false;
  ~TmpGuard() {
    if (!done) {
      std::error_code ignored;
      std::filesystem::remove(path, ignored);
    }
  }
};

}  // namespace

FileWriteError::FileWriteError(const std::filesystem::path& path, const std::string& reason)
    : std::runtime_error(fmt::format("cannot write {}: {}", path.string(), reason)),
      reason_(reason) {}

void write_file_atomic(const std::filesystem::path& path, std::string_view data) {
  std::filesystem::path tmp = path;
  tmp += ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    throw FileWriteError(path,
                         fmt::format("cannot create {}: {}", tmp.string(), error_text(errno)));
  }
  TmpGuard guard{tmp};
  const auto fail = [&](const char* what) {
    const int err = errno;
    ::close(fd);
    throw FileWriteError(path, fmt::format("{} {}: {}", what, tmp.string(), error_text(err)));
  };
  std::size_t done = 0;
  while (done < data.size()) {
    const ssize_t k = ::write(fd, data.data() + done, data.size() - done);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) fail("write error on");
    done += static_cast<std::size_t>(k);
  }
  if (::fsync(fd) != 0) fail("cannot flush to disk");
  if (::close(fd) != 0) {
    throw FileWriteError(path, fmt::format("cannot close {}: {}", tmp.string(), error_text(errno)));
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);  // atomic replacement (POSIX rename)
  if (ec) {
    throw FileWriteError(path,
                         fmt::format("cannot rename {} onto it: {}", tmp.string(), ec.message()));
  }
  guard.done = true;
  // make the rename itself durable: flush the folder's entry (best effort)
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : ".";
  if (const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC); dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

}  // namespace icedem
