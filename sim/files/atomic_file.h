#pragma once
// Files that appear complete or not at all: every output of the project (summary.json, the
// telemetry CSVs, the PNG plots and their scripts, llrr-sim's CSVs) is written to a temporary
// file in the destination's directory, flushed to disk (fsync), renamed over the final name
// and the directory entry synced too. A crash, a full disk or a file-size limit therefore
// leaves either the previous file or the new one under the final name, never a truncated
// one; what failed is a FileError naming the final path and the errno text.
// Not real-time (blocking I/O). Lives in sim/ so that firmware/, sim/ and host_tools/ share it.
#include <cstddef>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace llrr::sim::files {

class FileError : public std::runtime_error {
 public:
  // "cannot write PATH: REASON"
  FileError(const std::filesystem::path& path, const std::string& reason);
  const std::filesystem::path& path() const noexcept { return path_; }
  const std::string& reason() const noexcept { return reason_; }

 private:
  std::filesystem::path path_;
  std::string reason_;
};

// A new, empty, uniquely named temporary file next to `final_path` ("NAME.tmp.PID.N"), for
// a writer that is not us (gnuplot). Throws FileError naming `final_path`.
std::filesystem::path make_temporary_next_to(const std::filesystem::path& final_path);

// fsync `temporary`, rename it over `final_path`, fsync the directory. On failure the
// temporary is removed and FileError names `final_path`.
void commit_temporary(const std::filesystem::path& temporary, const std::filesystem::path& final_path);

// Streams into a temporary next to the final path; commit() makes it the final file.
// Destroyed without commit() (an exception, a failed write), the temporary is removed and
// the final path is left as it was.
class AtomicFile {
 public:
  // Creates the temporary. FileError when the directory is missing or not writable.
  explicit AtomicFile(std::filesystem::path final_path, std::size_t buffer_bytes = 64 * 1024);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  // Buffered; larger writes go straight through. FileError on a failed write (ENOSPC, EFBIG...).
  void write(std::string_view bytes);
  // Flush, fsync, rename over the final path, fsync the directory. FileError on failure
  // (the temporary is removed then).
  void commit();
  // Removes the temporary (idempotent).
  void discard() noexcept;

  const std::filesystem::path& path() const noexcept { return final_; }
  const std::filesystem::path& temporary_path() const noexcept { return temp_; }

 private:
  void flush();
  void write_fd(const char* data, std::size_t size);

  std::filesystem::path final_;
  std::filesystem::path temp_;
  int fd_ = -1;
  std::vector<char> buffer_;
  std::size_t used_ = 0;
};

// After a failed write: removes what a previous run left under `path` (a file or a link,
// never a directory), so that it cannot pass for this run's output.
void remove_stale(const std::filesystem::path& path) noexcept;

// The whole of `content` as `path`, atomically. Throws FileError.
void write_file_atomically(const std::filesystem::path& path, std::string_view content);

}  // namespace llrr::sim::files
