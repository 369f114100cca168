// llrr_plot: scripts from a CSV header, PNGs through gnuplot, clear failures.
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <sstream>

#include "host_tools/plot/plot.h"

namespace llrr::tools::plot {
namespace {

std::filesystem::path fresh_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("llrr_plot_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

std::filesystem::path write_csv(const std::filesystem::path& dir) {
  const auto csv = dir / "data.csv";
  std::ofstream out(csv);
  out << "t_s,a_rad,b_rad,c_A\r\n";  // CRLF: produced by some loggers
  for (int k = 0; k <= 100; ++k) {
    const double t = 0.01 * k;
    out << t << "," << t * t << "," << -t << "," << 0.5 << "\n";
  }
  return csv;
}

Figure two_panels() {
  Figure f;
  f.title = "test's figure";  // a quote, to exercise escaping
  f.panels = {{"angle (rad)", {{"a_rad", "a"}, {"b_rad", "b"}}}, {"current (A)", {{"c_A", "c"}}}};
  return f;
}

TEST(Plot, ReadsTheHeaderWithoutLineEndings) {
  const auto dir = fresh_dir("header");
  EXPECT_EQ(read_csv_header(write_csv(dir)), (std::vector<std::string>{"t_s", "a_rad", "b_rad", "c_A"}));
}

TEST(Plot, ScriptStacksOnePlotPerPanelUsingHeaderColumns) {
  const std::string gp = gnuplot_script(two_panels(), {"t_s", "a_rad", "b_rad", "c_A"}, "d.csv", "d.png");
  EXPECT_NE(gp.find("set multiplot layout 2,1 title 'test''s figure'"), std::string::npos) << gp;
  EXPECT_NE(gp.find("using 1:2 with lines"), std::string::npos) << gp;
  EXPECT_NE(gp.find("using 1:3 with lines"), std::string::npos) << gp;
  EXPECT_NE(gp.find("using 1:4 with lines"), std::string::npos) << gp;
  EXPECT_NE(gp.find("set ylabel 'current (A)'"), std::string::npos) << gp;
  std::size_t plots = 0;
  for (std::size_t pos = 0; (pos = gp.find("\nplot ", pos)) != std::string::npos; ++pos) ++plots;
  EXPECT_EQ(plots, 2u);
}

TEST(Plot, RendersAPngAndKeepsTheScriptNextToIt) {
  const auto dir = fresh_dir("render");
  const auto csv = write_csv(dir);
  const auto script = render_png(two_panels(), csv, dir / "fig.png");
  EXPECT_EQ(script, dir / "fig.gp");
  EXPECT_TRUE(std::filesystem::exists(script));
  std::ifstream in(dir / "fig.png", std::ios::binary);
  std::string magic(8, '\0');
  in.read(magic.data(), 8);
  EXPECT_EQ(magic, std::string("\x89PNG\r\n\x1a\n", 8));
}

TEST(Plot, NamesAMissingColumnAndTheFile) {
  const auto dir = fresh_dir("missing");
  const auto csv = write_csv(dir);
  Figure f = two_panels();
  f.panels[1].series.push_back({"d_V", "d"});
  try {
    render_png(f, csv, dir / "fig.png");
    FAIL() << "expected PlotError";
  } catch (const PlotError& e) {
    EXPECT_NE(std::string(e.what()).find("'d_V'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(csv.string()), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "fig.png"));
}

TEST(Plot, FailsClearlyWithoutGnuplot) {
  const auto dir = fresh_dir("nognuplot");
  const auto csv = write_csv(dir);
  try {
    render_png(two_panels(), csv, dir / "fig.png", RenderOptions{"llrr-no-such-gnuplot"});
    FAIL() << "expected PlotError";
  } catch (const PlotError& e) {
    EXPECT_NE(std::string(e.what()).find("llrr-no-such-gnuplot"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("gnuplot"), std::string::npos) << e.what();
  }
}

// gnuplot exits 0 over a truncated image when its writes fail: a stand-in that does exactly
// that must be caught, and nothing may be left under the PNG's name.
TEST(Plot, AnIncompleteImageIsAWriteErrorNotAPng) {
  const auto dir = fresh_dir("truncated");
  const auto csv = write_csv(dir);
  const auto fake = dir / "truncating-gnuplot";
  std::ofstream(fake) << "#!/bin/sh\nout=$(sed -n \"s/^set output '\\(.*\\)'$/\\1/p\" \"$1\")\n"
                         "printf '\\211PNG\\r\\n\\032\\n0123456789abcdef' > \"$out\"\nexit 0\n";
  std::filesystem::permissions(fake, std::filesystem::perms::owner_all);
  std::ofstream(dir / "fig.png") << "a previous run's image";
  try {
    render_png(two_panels(), csv, dir / "fig.png", RenderOptions{fake.string()});
    FAIL() << "expected FileError";
  } catch (const files::FileError& e) {
    EXPECT_EQ(std::string(e.what()), "cannot write " + (dir / "fig.png").string() +
                                         ": gnuplot wrote an incomplete image (24 bytes)");
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "fig.png"));
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
  }
}

TEST(Plot, RefusesEmptyFiguresAndMissingFiles) {
  const auto dir = fresh_dir("empty");
  const auto csv = write_csv(dir);
  EXPECT_THROW(render_png(Figure{}, csv, dir / "fig.png"), PlotError);
  Figure f = two_panels();
  f.panels[0].series.clear();
  EXPECT_THROW(render_png(f, csv, dir / "fig.png"), PlotError);
  EXPECT_THROW(render_png(two_panels(), dir / "nope.csv", dir / "fig.png"), PlotError);
}

}  // namespace
}  // namespace llrr::tools::plot
