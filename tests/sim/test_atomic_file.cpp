// sim/files/atomic_file: an output appears complete or not at all, and a failed write names
// the path and the errno text.
#include "sim/files/atomic_file.h"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <fstream>
#include <sstream>

namespace llrr::sim::files {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("llrr_atomic_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> entries(const fs::path& d) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(d)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

TEST(AtomicFile, ReplacesTheFileAndLeavesNoTemporary) {
  const fs::path d = fresh_dir("replace");
  write_file_atomically(d / "out.json", "first\n");
  write_file_atomically(d / "out.json", "second\n");
  EXPECT_EQ(read(d / "out.json"), "second\n");
  EXPECT_EQ(entries(d), std::vector<std::string>{"out.json"});
}

TEST(AtomicFile, StreamsLargerThanItsBuffer) {
  const fs::path d = fresh_dir("stream");
  std::string expected;
  {
    AtomicFile f(d / "big.csv", 16);
    for (int i = 0; i < 1000; ++i) {
      const std::string line = std::to_string(i) + (i % 7 == 0 ? std::string(40, 'x') : "") + "\n";
      f.write(line);
      expected += line;
    }
    EXPECT_FALSE(fs::exists(d / "big.csv"));  // nothing under the final name before commit
    f.commit();
  }
  EXPECT_EQ(read(d / "big.csv"), expected);
  EXPECT_EQ(entries(d), std::vector<std::string>{"big.csv"});
}

TEST(AtomicFile, UncommittedKeepsThePreviousFileAndRemovesTheTemporary) {
  const fs::path d = fresh_dir("uncommitted");
  write_file_atomically(d / "out.csv", "old\n");
  {
    AtomicFile f(d / "out.csv");
    f.write("half a new fi");
  }
  EXPECT_EQ(read(d / "out.csv"), "old\n");
  EXPECT_EQ(entries(d), std::vector<std::string>{"out.csv"});
}

TEST(AtomicFile, ADirectoryInTheWayIsAnErrorNamingPathAndReason) {
  const fs::path d = fresh_dir("dir");
  fs::create_directories(d / "summary.json");
  try {
    write_file_atomically(d / "summary.json", "{}\n");
    FAIL() << "expected FileError";
  } catch (const FileError& e) {
    EXPECT_EQ(std::string(e.what()), "cannot write " + (d / "summary.json").string() + ": " + std::strerror(EISDIR));
    EXPECT_EQ(e.path(), d / "summary.json");
  }
  EXPECT_TRUE(fs::is_directory(d / "summary.json"));
  EXPECT_EQ(entries(d), std::vector<std::string>{"summary.json"});
}

TEST(AtomicFile, AMissingDirectoryIsAnErrorNamingThePath) {
  const fs::path d = fresh_dir("missing");
  try {
    write_file_atomically(d / "nope" / "x.csv", "1\n");
    FAIL() << "expected FileError";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find((d / "nope" / "x.csv").string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(std::strerror(ENOENT)), std::string::npos) << e.what();
  }
}

// A full disk without a full disk: a child with RLIMIT_FSIZE below the content and SIGXFSZ
// ignored sees its writes fail with EFBIG. It reports the error text through a pipe.
TEST(AtomicFile, AFailedWriteLeavesNothingUnderTheFinalName) {
  const fs::path d = fresh_dir("efbig");
  write_file_atomically(d / "telemetry.csv", "previous\n");
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::close(fds[0]);
    const rlimit lim{4096, 4096};
    ::setrlimit(RLIMIT_FSIZE, &lim);
    ::signal(SIGXFSZ, SIG_IGN);
    std::string message = "no error";
    try {
      write_file_atomically(d / "telemetry.csv", std::string(100000, 'x'));
    } catch (const FileError& e) {
      message = e.what();
    }
    (void)!::write(fds[1], message.data(), message.size());
    ::_exit(0);
  }
  ::close(fds[1]);
  std::string message;
  char buf[512];
  for (ssize_t n; (n = ::read(fds[0], buf, sizeof buf)) > 0;) message.append(buf, static_cast<std::size_t>(n));
  ::close(fds[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  EXPECT_EQ(message, "cannot write " + (d / "telemetry.csv").string() + ": " + std::strerror(EFBIG));
  EXPECT_EQ(read(d / "telemetry.csv"), "previous\n");
  EXPECT_EQ(entries(d), std::vector<std::string>{"telemetry.csv"});
}

}  // namespace
}  // namespace llrr::sim::files
