#include "sim/files/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <system_error>

namespace llrr::sim::files {
namespace {

std::string errno_text(int err) { return std::strerror(err); }

std::filesystem::path directory_of(const std::filesystem::path& p) {
  const std::filesystem::path d = p.parent_path();
  return d.empty() ? std::filesystem::path(".") : d;
}

// A directory's entry for a renamed file is durable only once the directory is synced.
// Some file systems cannot sync a directory (EINVAL): nothing more can be done there.
void sync_directory(const std::filesystem::path& final_path) {
  const int dfd = ::open(directory_of(final_path).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd < 0) throw FileError(final_path, "cannot open its directory: " + errno_text(errno));
  const int rc = ::fsync(dfd);
  const int err = errno;
  ::close(dfd);
  if (rc != 0 && err != EINVAL) throw FileError(final_path, "cannot sync its directory: " + errno_text(err));
}

void remove_quietly(const std::filesystem::path& p) noexcept {
  if (!p.empty()) ::unlink(p.c_str());
}

// "NAME.tmp.PID.N", created exclusively with mode 0666 so the umask applies as to any file
// the user creates (mkstemp would make it 0600).
int open_temporary(const std::filesystem::path& final_path, std::filesystem::path& temp) {
  static std::atomic<unsigned> counter{0};
  if (final_path.filename().empty()) throw FileError(final_path, "not a file name");
  const std::string stem = (directory_of(final_path) / final_path.filename()).string() + ".tmp." +
                           std::to_string(::getpid()) + ".";
  for (;;) {
    const std::string name = stem + std::to_string(counter.fetch_add(1));
    const int fd = ::open(name.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0) {
      temp = name;
      return fd;
    }
    if (errno != EEXIST) {
      throw FileError(final_path, "cannot create a temporary file next to it: " + errno_text(errno));
    }
  }
}

}  // namespace

FileError::FileError(const std::filesystem::path& path, const std::string& reason)
    : std::runtime_error("cannot write " + path.string() + ": " + reason), path_(path), reason_(reason) {}

std::filesystem::path make_temporary_next_to(const std::filesystem::path& final_path) {
  std::filesystem::path temp;
  ::close(open_temporary(final_path, temp));
  return temp;
}

void commit_temporary(const std::filesystem::path& temporary, const std::filesystem::path& final_path) {
  const int fd = ::open(temporary.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    const int err = errno;
    remove_quietly(temporary);
    throw FileError(final_path, "cannot reopen its temporary " + temporary.string() + ": " + errno_text(err));
  }
  const int rc = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  if (rc != 0) {
    remove_quietly(temporary);
    throw FileError(final_path, errno_text(err));
  }
  if (::rename(temporary.c_str(), final_path.c_str()) != 0) {
    const int rerr = errno;
    remove_quietly(temporary);
    throw FileError(final_path, errno_text(rerr));
  }
  sync_directory(final_path);
}

AtomicFile::AtomicFile(std::filesystem::path final_path, std::size_t buffer_bytes)
    : final_(std::move(final_path)), buffer_(buffer_bytes == 0 ? 1 : buffer_bytes) {
  fd_ = open_temporary(final_, temp_);
}

AtomicFile::~AtomicFile() { discard(); }

void AtomicFile::write_fd(const char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd_, data, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      discard();
      throw FileError(final_, errno_text(err));
    }
    data += n;
    size -= static_cast<std::size_t>(n);
  }
}

void AtomicFile::flush() {
  if (used_ > 0) {
    const std::size_t n = used_;
    used_ = 0;
    write_fd(buffer_.data(), n);
  }
}

void AtomicFile::write(std::string_view bytes) {
  if (fd_ < 0) throw FileError(final_, "already committed or discarded");
  if (bytes.size() > buffer_.size() - used_) {
    flush();
    if (bytes.size() >= buffer_.size()) {
      write_fd(bytes.data(), bytes.size());
      return;
    }
  }
  std::memcpy(buffer_.data() + used_, bytes.data(), bytes.size());
  used_ += bytes.size();
}

void AtomicFile::commit() {
  if (fd_ < 0) throw FileError(final_, "already committed or discarded");
  flush();
  if (::fsync(fd_) != 0) {
    const int err = errno;
    discard();
    throw FileError(final_, errno_text(err));
  }
  if (::close(fd_) != 0) {
    const int err = errno;
    fd_ = -1;
    discard();
    throw FileError(final_, errno_text(err));
  }
  fd_ = -1;
  if (::rename(temp_.c_str(), final_.c_str()) != 0) {
    const int err = errno;
    discard();
    throw FileError(final_, errno_text(err));
  }
  temp_.clear();
  sync_directory(final_);
}

void AtomicFile::discard() noexcept {
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
  }
  remove_quietly(temp_);
  temp_.clear();
  used_ = 0;
}

void remove_stale(const std::filesystem::path& path) noexcept { ::unlink(path.c_str()); }

void write_file_atomically(const std::filesystem::path& path, std::string_view content) {
  AtomicFile f(path);
  f.write(content);
  f.commit();
}

}  // namespace llrr::sim::files
