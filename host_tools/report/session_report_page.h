#pragma once
// llrr-report: a session's plots (PNG through gnuplot) and a one-page HTML report, made on a
// PC from what the session wrote (summary.json, telemetry.csv): the robot's controller never
// plots. Not real-time. Throws std::runtime_error naming the file when the session folder
// cannot be read; sim::files::FileError when an output cannot be written.
#include <filesystem>
#include <string>
#include <vector>

namespace llrr::tools::report {

struct ReportOptions {
  bool plots = true;                // PNGs (needs gnuplot); the page is written either way
  std::string gnuplot = "gnuplot";
};

struct ReportResult {
  std::vector<std::string> files;     // written
  std::vector<std::string> warnings;  // e.g. a plot gnuplot could not render
};

// The figures llrr-report renders from telemetry.csv: file name and what it shows.
struct FigureSpec {
  const char* file;
  const char* title;
};
const std::vector<FigureSpec>& report_figures();

ReportResult write_report(const std::filesystem::path& session_dir, const ReportOptions& options = {});

// The page alone, from summary.json's text and the PNG names present (for tests).
std::string report_html(const std::string& summary_json, const std::vector<std::string>& pngs);

}  // namespace llrr::tools::report
