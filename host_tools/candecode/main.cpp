// llrr-candecode: decodes a can-utils `candump -L` log (file or stdin) with the LLRR codec.
#include <sys/stat.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <cstring>
#include <exception>
#include <fstream>
#include <iostream>
#include <string>

#include "sim/cli/checks.h"
#include "hal/can_protocol/can_config.h"
#include "host_tools/candecode/decode_log.h"

namespace {

constexpr int kExitDecoded = 0;
constexpr int kExitMalformedLines = 1;
constexpr int kExitCannotRun = 2;

// Empty when `path` (or stdin, fd 0) can be read as a log: a regular file or a pipe. A
// directory reads as an empty file and a device such as /dev/zero never ends.
std::string unreadable_log(const std::string& path) {
  struct stat st{};
  if (path == "-") {
    if (::fstat(STDIN_FILENO, &st) == 0 && S_ISDIR(st.st_mode)) return "<stdin>: is a directory";
    return {};
  }
  if (::stat(path.c_str(), &st) != 0) return "cannot open " + path + ": " + std::strerror(errno);
  if (S_ISREG(st.st_mode) || S_ISFIFO(st.st_mode)) return {};
  const char* kind = S_ISDIR(st.st_mode) ? "a directory" : S_ISCHR(st.st_mode) ? "a character device" : "not a regular file";
  return path + ": is " + std::string(kind) + ", not a log file or a pipe (use stdin for a device)";
}

int run(int argc, char** argv) {
  CLI::App app{"Decode a candump -L log of the LLRR drive bus (see hal/can_protocol/PROTOCOL.md)"};
  app.footer(llrr::cli::exit_codes_footer(
      {{kExitDecoded, "every line decoded or reported as undecodable"},
       {kExitMalformedLines, "some lines were malformed (each reported on stderr as LOG:LINE: malformed: why)"},
       {kExitCannotRun, "bad arguments, or the board or the log cannot be read (a regular file, a pipe or stdin)"}}));
  std::string board;
  std::string log = "-";
  bool json = false;
  app.add_option("--board", board, "The board's can.yaml, or its board.yaml (default: node ids 1..3)")
      ->check(llrr::cli::non_empty());
  app.add_flag("--json", json, "One JSON object per frame: t, iface, id, frame, signals");
  app.add_option("LOG", log, "candump -L log file; '-' or absent: stdin")->check(llrr::cli::non_empty());
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return llrr::cli::exit_for(app, e, kExitCannotRun);
  }

  llrr::hal::CanConfig config;
  try {
    if (!board.empty()) config = llrr::hal::load_can_config(llrr::hal::resolve_can_config_path(board));
  } catch (const std::exception& e) {
    std::cerr << "llrr-candecode: " << e.what() << '\n';
    return kExitCannotRun;
  }
  const llrr::hal::DriveProtocol protocol(config);

  if (const std::string why = unreadable_log(log); !why.empty()) {
    std::cerr << "llrr-candecode: " << why << '\n';
    return kExitCannotRun;
  }
  llrr::tools::DecodeLogSummary summary;
  if (log == "-") {
    summary = llrr::tools::decode_log(std::cin, "<stdin>", protocol, json, std::cout, std::cerr);
  } else {
    std::ifstream in(log, std::ios::binary);
    if (!in) {
      std::cerr << "llrr-candecode: cannot open " << log << ": " << std::strerror(errno) << '\n';
      return kExitCannotRun;
    }
    summary = llrr::tools::decode_log(in, log, protocol, json, std::cout, std::cerr);
  }
  std::cout.flush();
  llrr::tools::print_summary(summary, std::cerr);
  // Malformed lines are an error of the log, not of a frame: make scripts notice.
  return summary.malformed_lines == 0 ? kExitDecoded : kExitMalformedLines;
}

}  // namespace

int main(int argc, char** argv) { return llrr::cli::run_main("llrr-candecode", run, argc, argv, kExitCannotRun); }
