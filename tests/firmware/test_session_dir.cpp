#include "firmware/controller/session_dir.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <stdexcept>
#include <string>

namespace fs = std::filesystem;

namespace llrr::firmware {
namespace {

TEST(SessionDir, NameIsTheUtcStartInIsoBasicFormat) {
  EXPECT_EQ(session_dir_name(0), "19700101T000000Z");
  // 2026-12-18 13:59:00 UTC = 20805 days + 50340 s after the epoch.
  EXPECT_EQ(session_dir_name(static_cast<std::time_t>(20805) * 86400 + 50340), "20261218T135900Z");
}

TEST(SessionDir, NeverReusesAFolderThatExists) {
  const fs::path root = fs::path(::testing::TempDir()) / "llrr_session_dir" / "sessions";
  fs::remove_all(root.parent_path());
  const std::time_t t = 1'000'000'000;  // 20010909T014640Z
  const std::string first = create_session_dir(root.string(), t);  // creates the root too
  const std::string second = create_session_dir(root.string(), t);
  const std::string third = create_session_dir(root.string(), t);
  EXPECT_EQ(first, (root / "20010909T014640Z").string());
  EXPECT_EQ(second, first + "-2");
  EXPECT_EQ(third, first + "-3");
  for (const auto& d : {first, second, third}) EXPECT_TRUE(fs::is_directory(d)) << d;
  EXPECT_EQ(create_session_dir(root.string(), t + 1), (root / "20010909T014641Z").string());
}

TEST(SessionDir, AnUnwritableRootIsAnErrorNamingIt) {
  const fs::path root = fs::path(::testing::TempDir()) / "llrr_session_dir_file";
  fs::remove_all(root);
  { std::FILE* f = std::fopen(root.c_str(), "w"); ASSERT_NE(f, nullptr); std::fclose(f); }  // a file, not a folder
  try {
    create_session_dir((root / "sessions").string(), 0);
    FAIL() << "a root under a regular file was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find((root / "sessions").string()), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace llrr::firmware
