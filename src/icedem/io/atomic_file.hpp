// Writing a file so that a reader never sees half of it and a crash never leaves a damaged one:
// the data go to path + ".tmp", which is flushed to the disk (fsync), renamed onto path (atomic
// on POSIX) and the folder entry flushed too. The temporary file is removed on every failure.
// The one writer of results, checkpoints and snapshots.
#pragma once

#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>

namespace icedem {

// Why a file could not be written: "cannot write PATH: REASON".
class FileWriteError : public std::runtime_error {
 public:
  FileWriteError(const std::filesystem::path& path, const std::string& reason);
  const std::string& reason() const { return reason_; }

 private:
  std::string reason_;
};

// Writes `data` to `path` atomically and durably. Throws FileWriteError.
void write_file_atomic(const std::filesystem::path& path, std::string_view data);

// Writes what `body(std::ostream&)` streams to `path` atomically and durably (assembled in
// memory first). Throws FileWriteError, or what `body` throws.
template <class Body>
void write_stream_atomic(const std::filesystem::path& path, Body&& body) {
  std::ostringstream out;
  body(out);
  write_file_atomic(path, std::string_view(out.view()));
}

// The text form most callers use.
inline void write_text_atomic(const std::filesystem::path& path, const std::string& text) {
  write_file_atomic(path, std::string_view(text));
}

}  // namespace icedem
