// The strict configuration reader, through the real loaders: every hole a hostile-input run
// found in the YAML files (duplicate keys, octal-looking integers, directories, NUL bytes,
// invalid UTF-8, unreadable files) is refused with FILE:LINE:COL and the key, and every
// shipped file still loads. Expected positions are computed from the test's own text.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "firmware/config/board_config.h"
#include "firmware/config/patient_profile.h"
#include "firmware/exercise/exercise.h"
#include "hal/can_protocol/can_config.h"
#include "sim/params/robot_params_yaml.h"
#include "sim/world/world_yaml.h"
#include "sim/yaml/config_reader.h"

namespace llrr::sim::yaml {
namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;

const fs::path kRoot(LLRR_SOURCE_DIR);

std::string read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// "LINE:COL" (1-based) of the `nth` occurrence (0-based) of `needle` in `text`.
std::string pos_of(const std::string& text, const std::string& needle, int nth = 0) {
  std::size_t at = text.find(needle);
  for (int i = 0; i < nth && at != std::string::npos; ++i) at = text.find(needle, at + 1);
  if (at == std::string::npos) return "<" + needle + " not in the text>";
  const std::size_t line_start = text.rfind('\n', at) == std::string::npos ? 0 : text.rfind('\n', at) + 1;
  const auto line = 1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n');
  return std::to_string(line) + ":" + std::to_string(at - line_start + 1);
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

class StrictConfig : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) /
           ("llrr_strict_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    fs::copy_file(kRoot / "boards/sim/robot.yaml", dir_ / "robot.yaml");
    board_text_ = read_all(kRoot / "boards/sim/board.yaml");
  }
  void TearDown() override {
    std::error_code ec;
    fs::permissions(dir_, fs::perms::owner_all, fs::perm_options::add, ec);
    fs::remove_all(dir_, ec);
  }

  std::string write(const std::string& name, const std::string& text) const {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }

  template <typename Load>
  static std::string error_of(Load&& load) {
    try {
      load();
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "<loaded>";
  }

  std::string board_error(const std::string& text) const {
    const std::string path = write("board.yaml", text);
    return error_of([&] { (void)firmware::load_board_config(path); });
  }
  std::string can_error(const std::string& text) const {
    const std::string path = write("can.yaml", text);
    return error_of([&] { (void)hal::load_can_config(path); });
  }

  fs::path dir_;
  std::string board_text_;
};

TEST_F(StrictConfig, DuplicateScalarKeyNamesBothLines) {
  const std::string text = board_text_ + "supply_V: 2\n";
  const std::string file = (dir_ / "board.yaml").string();
  EXPECT_THAT(board_error(text), AllOf(HasSubstr(file + ":" + pos_of(text, "supply_V:", 1) + ": duplicate key 'supply_V'"),
                                       HasSubstr("(first at " + file + ":" + pos_of(text, "supply_V:", 0) + ")")));
}

TEST_F(StrictConfig, DuplicatedLimitsSectionInARealBoardFile) {
  // A second limits: section with a tighter knee limit: yaml-cpp keeps both, lookups see the first.
  const std::string text =
      board_text_ + "limits:\n  knee: {soft_min_deg: -60, soft_max_deg: 0, hard_min_deg: -65, hard_max_deg: 5,\n"
                    "         velocity_max_deg_s: 100, current_max_A: 5, tracking_error_max_deg: 5}\n";
  const std::string file = (dir_ / "board.yaml").string();
  const auto line_of = [&text](std::size_t newline) {
    return std::to_string(1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(newline) + 1, '\n'));
  };
  EXPECT_THAT(board_error(text), HasSubstr(file + ":" + line_of(text.rfind("\nlimits:")) + ":1: duplicate key 'limits' (first at " +
                                           file + ":" + line_of(text.find("\nlimits:")) + ":1)"));
}

TEST_F(StrictConfig, DuplicateKeyInsideANestedMap) {
  const std::string text = replaced(board_text_, "soft_max_deg: 2,", "soft_max_deg: 2, soft_max_deg: 1,");
  EXPECT_THAT(board_error(text), AllOf(HasSubstr(":" + pos_of(text, "soft_max_deg: 1") + ": duplicate key 'limits.knee.soft_max_deg'"),
                                       HasSubstr("first at " + (dir_ / "board.yaml").string() + ":" +
                                                 pos_of(text, "soft_max_deg: 2,"))));
}

TEST_F(StrictConfig, LeadingZeroIntegerIsRefusedNotReadAsOctal) {
  const std::string text = replaced(board_text_, "counts_per_motor_rev: 4096", "counts_per_motor_rev: 010");
  EXPECT_THAT(board_error(text),
              AllOf(HasSubstr((dir_ / "board.yaml").string() + ":" + pos_of(text, "010") +
                              ": encoders.counts_per_motor_rev = 010: a leading zero is not allowed")));
}

TEST_F(StrictConfig, LeadingZeroCanIdIsRefusedHexAndDecimalAccepted) {
  const std::string can = read_all(kRoot / "boards/vcan-bench/can.yaml");
  const std::string octal = replaced(can, "command_id: 0x200", "command_id: 0200");
  EXPECT_THAT(can_error(octal), HasSubstr((dir_ / "can.yaml").string() + ":" + pos_of(octal, "0200") +
                                          ": command_id = 0200: a leading zero is not allowed"));
  EXPECT_EQ(hal::load_can_config(write("can.yaml", can)).command_id, 0x200u);
  EXPECT_EQ(hal::load_can_config(write("can.yaml", replaced(can, "command_id: 0x200", "command_id: 512"))).command_id,
            512u);
  EXPECT_EQ(hal::load_can_config(write("can.yaml", replaced(can, "command_id: 0x200", "command_id: 0X1aB"))).command_id,
            0x1ABu);
  EXPECT_THAT(can_error(replaced(can, "command_id: 0x200", "command_id: 0x800")),
              AllOf(HasSubstr("command_id = 0x800: out of range, allowed [0, 2047] (0x0..0x7FF)")));
  EXPECT_THAT(can_error(replaced(can, "command_id: 0x200", "command_id: -0x10")), HasSubstr("takes no sign"));
  EXPECT_THAT(can_error(replaced(can, "command_id: 0x200", "command_id: 0x")), HasSubstr("expected hexadecimal digits"));
}

TEST_F(StrictConfig, HexadecimalOutsideCanIdsIsRefused) {
  const std::string text = replaced(board_text_, "counts_per_motor_rev: 4096", "counts_per_motor_rev: 0x1000");
  EXPECT_THAT(board_error(text), HasSubstr("encoders.counts_per_motor_rev = 0x1000: hexadecimal (0x...) is accepted only "
                                           "for CAN ids"));
  EXPECT_THAT(board_error(replaced(board_text_, "supply_V: 24", "supply_V: 0x18")),
              HasSubstr("supply_V = 0x18: hexadecimal"));
}

TEST(NumberSyntax, DecimalsAcceptedLeadingZerosRefused) {
  const auto value = [](const std::string& v) {
    ConfigReader r = ConfigReader::load_string("x: " + v + "\n", "n.yaml");
    double x = -999.0;
    r.number("x", x, -1e300, 1e300);
    return x;
  };
  EXPECT_EQ(value("0"), 0.0);
  EXPECT_EQ(value("0.5"), 0.5);
  EXPECT_EQ(value("-0.25"), -0.25);
  EXPECT_EQ(value("+3"), 3.0);
  EXPECT_EQ(value("12.75"), 12.75);
  EXPECT_EQ(value(".5"), 0.5);
  EXPECT_EQ(value("2."), 2.0);
  EXPECT_EQ(value("1e-3"), 0.001);
  EXPECT_EQ(value("2.5E+2"), 250.0);
  EXPECT_EQ(value("0e5"), 0.0);
  EXPECT_EQ(value("\"7.5\""), 7.5);
  const auto refusal = [](const std::string& v) {
    try {
      ConfigReader r = ConfigReader::load_string("x: " + v + "\n", "n.yaml");
      double x = 0.0;
      r.number("x", x, -1e300, 1e300);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("<accepted>");
  };
  for (const char* v : {"007.5", "00", "-01", "010", "01e3"}) {
    EXPECT_THAT(refusal(v), HasSubstr(std::string("n.yaml:1:4: x = ") + v + ": a leading zero is not allowed")) << v;
  }
  for (const char* v : {"1,5", "1.2.3", "e5", "1e", "--1", "+", ".", "1_000", "0b101", "12abc", "1 2"}) {
    EXPECT_THAT(refusal(v), HasSubstr(std::string("n.yaml:1:4: x = ") + v + ": expected a number")) << v;
  }
  for (const char* v : {".inf", "-.Inf", ".NaN", "nan", "inf"}) {
    EXPECT_THAT(refusal(v), HasSubstr(": must be a finite number")) << v;
  }
  EXPECT_THAT(refusal("1e999"), HasSubstr("x = 1e999: out of the range of a double"));
  EXPECT_THAT(refusal("1e-400"), HasSubstr("x = 1e-400: out of the range of a double"));
  EXPECT_THAT(refusal("0x10"), HasSubstr("hexadecimal (0x...) is accepted only for CAN ids"));
}

TEST(NumberSyntax, IntegersDecimalOnly) {
  const auto refusal = [](const std::string& v) {
    try {
      ConfigReader r = ConfigReader::load_string("n: " + v + "\n", "i.yaml");
      std::int64_t n = 0;
      r.integer("n", n, INT64_MIN, INT64_MAX);
      return "<accepted " + std::to_string(n) + ">";
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
  };
  EXPECT_EQ(refusal("0"), "<accepted 0>");
  EXPECT_EQ(refusal("-42"), "<accepted -42>");
  EXPECT_EQ(refusal("+7"), "<accepted 7>");
  EXPECT_EQ(refusal("9223372036854775807"), "<accepted 9223372036854775807>");
  EXPECT_EQ(refusal("-9223372036854775808"), "<accepted -9223372036854775808>");
  EXPECT_THAT(refusal("9223372036854775808"), HasSubstr("i.yaml:1:4: n = 9223372036854775808: too large"));
  EXPECT_THAT(refusal("0200"), HasSubstr("i.yaml:1:4: n = 0200: a leading zero is not allowed"));
  EXPECT_THAT(refusal("2.0"), HasSubstr("n = 2.0: expected an integer"));
  EXPECT_THAT(refusal("1e3"), HasSubstr("n = 1e3: expected an integer"));
  EXPECT_THAT(refusal("0o17"), HasSubstr("n = 0o17: expected an integer"));
}

TEST_F(StrictConfig, DirectoryAsBoardFileIsRefusedByPath) {
  const fs::path d = dir_ / "a_directory.yaml";
  fs::create_directory(d);
  EXPECT_EQ(error_of([&] { (void)firmware::load_board_config(d.string()); }),
            d.string() + ": is a directory, not a configuration file");
}

TEST_F(StrictConfig, DirectoryAsRobotPathIsRefusedByPath) {
  fs::create_directory(dir_ / "robot_dir");
  const std::string text = replaced(board_text_, "robot: robot.yaml", "robot: robot_dir");
  const std::string robot = (dir_ / "robot_dir").lexically_normal().string();
  EXPECT_THAT(board_error(text),
              AllOf(HasSubstr((dir_ / "board.yaml").string() + ":" + pos_of(text, "robot_dir") + ": robot: robot file '" +
                              robot + "' refused"),
                    HasSubstr(robot + ": is a directory, not a configuration file")));
}

TEST_F(StrictConfig, DirectoryAsExerciseIsRefusedByPathNotAsAnUnknownName) {
  const fs::path d = dir_ / "gait_dir";
  fs::create_directory(d);
  EXPECT_EQ(error_of([&] { (void)firmware::load_exercise(d.string()); }),
            d.string() + ": is a directory, not a configuration file");
  EXPECT_THAT(error_of([&] { (void)firmware::load_exercise((dir_ / "absent.yaml").string()); }),
              HasSubstr("neither a built-in exercise (cpm-knee"));
}

TEST_F(StrictConfig, FifoIsRefusedWithoutBlocking) {
  const fs::path fifo = dir_ / "fifo.yaml";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(error_of([&] { (void)load_robot_params(fifo.string()); }),
            fifo.string() + ": not a regular file (a device, FIFO or socket), refused");
  EXPECT_EQ(error_of([] { (void)load_robot_params("/dev/zero"); }),
            "/dev/zero: not a regular file (a device, FIFO or socket), refused");
}

TEST_F(StrictConfig, NulByteIsReportedWithItsPosition) {
  std::string text = board_text_;
  const std::size_t at = text.find("posture");
  ASSERT_NE(at, std::string::npos);
  const std::string where = pos_of(text, "posture");
  text.insert(at, 1, '\0');
  EXPECT_THAT(board_error(text), HasSubstr((dir_ / "board.yaml").string() + ":" + where + ": NUL byte (0x00) at byte offset " +
                                           std::to_string(at)));
}

TEST_F(StrictConfig, InvalidUtf8IsReportedWithItsPosition) {
  const std::string text = replaced(board_text_, "board: ", "board: caf\xe9-");
  const std::string where = pos_of(text, "\xe9");
  EXPECT_THAT(board_error(text), HasSubstr((dir_ / "board.yaml").string() + ":" + where + ": invalid UTF-8 (byte 0xE9"));
  // Valid multi-byte UTF-8 in a comment or a string is fine; overlong and surrogate forms are not.
  EXPECT_EQ(board_error(replaced(board_text_, "board: ", "# Kniegelenk, 膝 — ok\nboard: ")), "<loaded>");
  EXPECT_THAT(board_error(replaced(board_text_, "board: ", "# \xc0\xaf\nboard: ")), HasSubstr("invalid UTF-8 (byte 0xC0"));
  EXPECT_THAT(board_error(replaced(board_text_, "board: ", "# \xed\xa0\x80\nboard: ")), HasSubstr("invalid UTF-8 (byte 0xED"));
  EXPECT_THAT(board_error(replaced(board_text_, "board: ", "# \x04\nboard: ")), HasSubstr("control character 0x04"));
}

// Root reads any file whatever its mode, so as root the check runs in a child that has
// given up root (uid/gid 65534); otherwise in-process.
TEST_F(StrictConfig, UnreadableFileIsRefusedByPath) {
  const std::string path = write("robot.yaml", read_all(kRoot / "boards/sim/robot.yaml"));
  ASSERT_EQ(::chmod(path.c_str(), 0), 0);
  const std::string expected = path + ": cannot open file: Permission denied";
  if (::geteuid() != 0) {
    EXPECT_EQ(error_of([&] { (void)load_robot_params(path); }), expected);
    return;
  }
  // The unprivileged child must reach the file.
  for (fs::path p = dir_; !p.empty() && p != p.root_path(); p = p.parent_path()) {
    fs::permissions(p, fs::perms::others_exec | fs::perms::group_exec, fs::perm_options::add);
  }
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::close(fds[0]);
    if (::setgid(65534) != 0 || ::setuid(65534) != 0) ::_exit(2);
    const std::string msg = error_of([&] { (void)load_robot_params(path); });
    const ssize_t n = ::write(fds[1], msg.data(), msg.size());
    ::_exit(n == static_cast<ssize_t>(msg.size()) ? 0 : 3);
  }
  ::close(fds[1]);
  std::string msg;
  char buf[512];
  for (ssize_t n; (n = ::read(fds[0], buf, sizeof buf)) > 0;) msg.append(buf, static_cast<std::size_t>(n));
  ::close(fds[0]);
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 0) << "the child could not drop root";
  EXPECT_EQ(msg, expected);
}

TEST_F(StrictConfig, ValueErrorsCarryLineAndColumn) {
  const std::string text = replaced(board_text_, "supply_V: 24", "supply_V: 99");
  EXPECT_THAT(board_error(text), HasSubstr((dir_ / "board.yaml").string() + ":" + pos_of(text, "99") +
                                           ": supply_V = 99: out of range, allowed [1, 60] V"));
  const std::string typo = replaced(board_text_, "supply_V: 24", "suply_V: 24");
  EXPECT_THAT(board_error(typo), HasSubstr((dir_ / "board.yaml").string() + ":" + pos_of(typo, "suply_V") +
                                           ": suply_V: unknown key"));
}

TEST(StrictDocument, AnchorsAliasesSecondDocumentsAndComplexKeysRefused) {
  const auto refusal = [](const std::string& text) {
    try {
      (void)ConfigReader::load_string(text, "d.yaml");
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("<loaded>");
  };
  EXPECT_THAT(refusal("a: &x 1\nb: *x\n"), HasSubstr("d.yaml:1:4: anchors (&name) are not supported"));
  EXPECT_THAT(refusal("a: 1\n---\nb: 2\n"), HasSubstr("d.yaml:2:1: a second YAML document"));
  EXPECT_THAT(refusal("? [a, b]\n: 1\n"), HasSubstr("a key must be a plain scalar, not a sequence"));
  EXPECT_THAT(refusal("a:\n  - {x: 1, x: 2}\n"), HasSubstr("d.yaml:2:12: duplicate key 'a[0].x' (first at d.yaml:2:6)"));
  EXPECT_THAT(refusal("a: [1, 2\n"), HasSubstr("d.yaml:"));
  // Nesting deeper than yaml-cpp's guard is a ConfigError, not a stack overflow.
  EXPECT_THAT(refusal("a: " + std::string(5000, '[') + std::string(5000, ']') + "\n"),
              AllOf(HasSubstr("d.yaml:1:"), HasSubstr("malformed YAML")));
  EXPECT_EQ(refusal("# only a comment\n"), "<loaded>");
  EXPECT_EQ(refusal(""), "<loaded>");
}

TEST(ShippedFiles, AllBoardsRobotsCanAndBuiltinExercisesLoad) {
  int boards = 0;
  int others = 0;
  int worlds = 0;
  int patients = 0;
  int board_exercises = 0;
  {
    for (const auto& e : fs::recursive_directory_iterator(kRoot / "boards")) {
      if (e.path().extension() != ".yaml") continue;
      SCOPED_TRACE(e.path().string());
      const std::string name = e.path().filename().string();
      if (name == "robot.yaml") {
        EXPECT_NO_THROW((void)load_robot_params(e.path().string()));
        ++others;
      } else if (name == "can.yaml") {
        EXPECT_NO_THROW((void)hal::load_can_config(e.path().string()));
        ++others;
      } else if (e.path().parent_path().filename() == "worlds") {
        EXPECT_NO_THROW((void)load_world(e.path().string()));
        ++worlds;
      } else if (e.path().parent_path().filename() == "patients") {
        EXPECT_NO_THROW((void)firmware::load_patient_profile(e.path().string()));
        ++patients;
      } else if (e.path().parent_path().filename() == "exercises") {
        EXPECT_NO_THROW((void)firmware::load_exercise(e.path().string()));
        ++board_exercises;
      } else {
        EXPECT_NO_THROW((void)firmware::load_board_config(e.path().string()));
        ++boards;
      }
    }
  }
  int exercises = 0;
  for (const auto& e : fs::directory_iterator(kRoot / "firmware/exercise/builtin")) {
    if (e.path().extension() != ".yaml") continue;
    SCOPED_TRACE(e.path().string());
    EXPECT_NO_THROW((void)firmware::load_exercise(e.path().string()));
    ++exercises;
  }
  // Counted from the tree today: 4 board files, 3 robots + 2 can.yaml, 9 worlds, 4 patient
  // profiles, 1 board exercise, 4 built-in exercises.
  EXPECT_GE(boards, 4);
  EXPECT_GE(others, 5);
  EXPECT_GE(worlds, 9);
  EXPECT_GE(board_exercises, 1);
  EXPECT_GE(patients, 4);
  EXPECT_GE(exercises, 4);
}

}  // namespace
}  // namespace llrr::sim::yaml
