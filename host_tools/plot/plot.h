#pragma once
// Renders a CSV (one header line, comma-separated numbers) to a PNG through gnuplot:
// a figure of N stacked panels sharing one time axis, each panel a list of series.
// The gnuplot script is written next to the PNG (NAME.png -> NAME.gp) so a figure can be
// re-rendered or tweaked by hand. Both files are written atomically (sim/files/atomic_file.h):
// gnuplot renders into a temporary and only a complete PNG is renamed into place. Not
// real-time. Throws PlotError (bad figure or CSV, gnuplot missing or failing) or
// sim::files::FileError (an output could not be written: its path and the reason).
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/files/atomic_file.h"

namespace llrr::tools::plot {

namespace files = llrr::sim::files;

class PlotError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Series {
  std::string column;  // CSV header name, e.g. "q1_rad"
  std::string label;   // legend text, e.g. "hip q1"
  bool points = false; // markers instead of a line (scattered data, e.g. one value per run)
};

struct Panel {
  std::string y_label;  // with units, e.g. "angle (rad)"
  std::vector<Series> series;
};

struct Figure {
  std::string title;
  std::string time_column = "t_s";
  std::string x_label = "time (s)";
  std::vector<Panel> panels;
  int width_px = 1100;
  int panel_height_px = 300;
};

struct RenderOptions {
  std::string gnuplot = "gnuplot";  // executable, looked up on PATH
};

// Column names of the CSV's first line ("\r" and surrounding blanks stripped).
std::vector<std::string> read_csv_header(const std::filesystem::path& csv);

// The gnuplot script for `figure`; every series column must be in `header`.
std::string gnuplot_script(const Figure& figure, const std::vector<std::string>& header,
                           const std::filesystem::path& csv, const std::filesystem::path& png);

// Writes the script next to `png` and runs gnuplot on it; returns the script's path.
std::filesystem::path render_png(const Figure& figure, const std::filesystem::path& csv,
                                 const std::filesystem::path& png, const RenderOptions& options = {});

}  // namespace llrr::tools::plot
