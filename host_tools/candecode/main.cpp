// llrr-candecode: decodes a can-utils `candump -L` log (file or stdin) with the LLRR codec.
#include <CLI/CLI.hpp>
#include <fstream>
#include <iostream>

#include "hal/can_protocol/can_config.h"
#include "host_tools/candecode/decode_log.h"
#include "sim/yaml/config_reader.h"

int main(int argc, char** argv) {
  CLI::App app{"Decode a candump -L log of the LLRR drive bus (see hal/can_protocol/PROTOCOL.md)"};
  std::string board;
  std::string log = "-";
  bool json = false;
  app.add_option("--board", board, "The board's can.yaml, or its board.yaml (default: node ids 1..3)");
  app.add_flag("--json", json, "One JSON object per frame: t, iface, id, frame, signals");
  app.add_option("LOG", log, "candump -L log file; '-' or absent: stdin");
  CLI11_PARSE(app, argc, argv);

  llrr::hal::CanConfig config;
  try {
    if (!board.empty()) config = llrr::hal::load_can_config(llrr::hal::resolve_can_config_path(board));
  } catch (const llrr::sim::yaml::ConfigError& e) {
    std::cerr << "llrr-candecode: " << e.what() << '\n';
    return 2;
  }
  const llrr::hal::DriveProtocol protocol(config);

  llrr::tools::DecodeLogSummary summary;
  if (log == "-") {
    summary = llrr::tools::decode_log(std::cin, "<stdin>", protocol, json, std::cout, std::cerr);
  } else {
    std::ifstream in(log);
    if (!in) {
      std::cerr << "llrr-candecode: cannot open " << log << '\n';
      return 2;
    }
    summary = llrr::tools::decode_log(in, log, protocol, json, std::cout, std::cerr);
  }
  std::cout.flush();
  llrr::tools::print_summary(summary, std::cerr);
  // Malformed lines are an error of the log, not of a frame: make scripts notice.
  return summary.malformed_lines == 0 ? 0 : 1;
}
