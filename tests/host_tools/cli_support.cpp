#include "cli_support.h"

#include "tests/support/run_command.h"

#include <unistd.h>
#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace llrr::test {

CliResult run_llrr_sim(const std::string& args) {
  const CommandResult r = run_command(std::string(LLRR_BIN_DIR) + "/llrr-sim " + args);
  return {r.exit_code, r.out, r.err};
}

std::filesystem::path fresh_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("llrr_sim_cli_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

std::size_t Csv::col(const std::string& name) const {
  for (std::size_t c = 0; c < columns.size(); ++c)
    if (columns[c] == name) return c;
  throw std::runtime_error("no column " + name);
}

Csv read_csv(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path.string());
  Csv csv;
  std::getline(in, csv.header_line);
  {
    std::stringstream ss(csv.header_line);
    std::string cell;
    while (std::getline(ss, cell, ',')) csv.columns.push_back(cell);
  }
  std::string line;
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) row.push_back(std::stod(cell));
    if (row.size() != csv.columns.size()) throw std::runtime_error("ragged row in " + path.string() + ": " + line);
    csv.rows.push_back(std::move(row));
  }
  return csv;
}

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string cat(std::initializer_list<std::string_view> parts) {
  std::string out;
  for (const auto p : parts) out.append(p);
  return out;
}

std::string joint_column(std::string_view prefix, int j, std::string_view suffix) {
  return cat({prefix, std::to_string(j + 1), suffix});
}

}  // namespace llrr::test
