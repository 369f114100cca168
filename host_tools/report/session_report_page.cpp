#include "host_tools/report/session_report_page.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "host_tools/plot/plot.h"
#include "sim/files/atomic_file.h"

namespace llrr::tools::report {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
constexpr std::array<const char*, 3> kJoints{"hip", "knee", "ankle"};

plot::Figure angle_figure() {
  plot::Figure f;
  f.title = "reference vs measured joint angle (model angles)";
  for (int j = 1; j <= 3; ++j) {
    const std::string n = std::to_string(j);
    const std::string name = kJoints[static_cast<std::size_t>(j - 1)];
    f.panels.push_back({name + " angle (rad)", {{"q_ref" + n + "_rad", name + " reference"}, {"q" + n + "_rad", name + " measured"}}});
  }
  return f;
}

plot::Figure three_series(const std::string& title, const std::string& y, const std::string& prefix, const std::string& suffix) {
  plot::Figure f;
  f.title = title;
  plot::Panel p;
  p.y_label = y;
  for (int j = 1; j <= 3; ++j) p.series.push_back({prefix + std::to_string(j) + suffix, kJoints[static_cast<std::size_t>(j - 1)]});
  f.panels.push_back(p);
  return f;
}

plot::Figure figure_for(const std::string& file) {
  if (file == "angles.png") return angle_figure();
  if (file == "currents.png") return three_series("measured motor currents", "current (A)", "i", "_A");
  return three_series("commanded motor voltages", "voltage (V)", "u", "_V");
}

std::string escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

std::string text(const json& j) {
  if (j.is_null()) return "—";
  if (j.is_string()) return escape(j.get<std::string>());
  if (j.is_number_float()) {
    char b[32];
    std::snprintf(b, sizeof b, "%.3f", j.get<double>());
    return b;
  }
  return escape(j.dump());
}

std::string field(const json& s, const char* key) { return s.contains(key) ? text(s[key]) : "—"; }

std::string joint_row(const char* label, const json& s, const char* key) {
  std::string r = "<tr><th>" + std::string(label) + "</th>";
  for (std::size_t j = 0; j < 3; ++j) {
    r += "<td>" + (s.contains(key) && s[key].is_array() && s[key].size() == 3 ? text(s[key][j]) : std::string("—")) + "</td>";
  }
  return r + "</tr>\n";
}

std::string read_file(const fs::path& p) {
  std::ifstream in(p);
  if (!in) throw std::runtime_error("cannot read " + p.string());
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

const std::vector<FigureSpec>& report_figures() {
  static const std::vector<FigureSpec> f{{"angles.png", "reference vs measured joint angles"},
                                         {"currents.png", "measured motor currents"},
                                         {"voltages.png", "commanded motor voltages"}};
  return f;
}

std::string report_html(const std::string& summary_json, const std::vector<std::string>& pngs) {
  json s;
  try {
    s = json::parse(summary_json);
  } catch (const json::exception& e) {
    throw std::runtime_error(std::string("summary.json does not parse: ") + e.what());
  }
  std::ostringstream h;
  const std::string title = "LLRR session: " + field(s, "exercise") + " with " + field(s, "controller");
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>" << title << "</title>\n"
    << "<style>body{font-family:sans-serif;max-width:1150px;margin:auto}table{border-collapse:collapse;margin:0.5em 0}"
       "td,th{border:1px solid #bbb;padding:2px 8px;text-align:left}.fault{color:#a00}.ok{color:#060}</style></head><body>\n";
  h << "<h1>" << title << "</h1>\n";
  const std::string end = s.value("end", std::string("?"));
  h << "<p class=\"" << (end == "completed" ? "ok" : "fault") << "\">session " << escape(end) << " (exit "
    << field(s, "exit_code") << ")" << (s.value("reason", std::string()).empty() ? "" : ": " + field(s, "reason"))
    << "</p>\n";
  h << "<table>\n<tr><th>board</th><td>" << field(s, "board") << "</td></tr>\n<tr><th>backend</th><td>"
    << field(s, "backend") << "</td></tr>\n<tr><th>world</th><td>" << field(s, "world")
    << "</td></tr>\n<tr><th>length</th><td>" << field(s, "duration_s") << " s, " << field(s, "cycles") << " cycles at "
    << field(s, "rate_hz") << " Hz</td></tr>\n";
  if (s.contains("patient") && s["patient"].is_object()) {
    const json& p = s["patient"];
    h << "<tr><th>patient</th><td>" << field(p, "name") << " (" << field(p, "path") << "), " << field(p, "height_m")
      << " m, " << field(p, "mass_kg") << " kg</td></tr>\n";
  }
  if (s.contains("referencing") && s["referencing"].is_object()) {
    h << "<tr><th>referencing</th><td>" << field(s["referencing"], "method") << ", ok " << field(s["referencing"], "ok")
      << "</td></tr>\n";
  }
  h << "</table>\n<h2>Figures</h2>\n<table>\n<tr><th></th><th>hip</th><th>knee</th><th>ankle</th></tr>\n"
    << joint_row("rms tracking error (deg)", s, "rms_error_deg") << joint_row("max tracking error (deg)", s, "max_error_deg")
    << joint_row("start step (deg)", s, "start_step_deg") << joint_row("peak current (A)", s, "peak_current_A")
    << joint_row("peak winding estimate (°C)", s, "peak_winding_estimate_C");
  if (s.contains("truth") && s["truth"].is_object()) {
    const json& t = s["truth"];
    h << joint_row("true min angle (deg)", t, "min_q_deg") << joint_row("true max angle (deg)", t, "max_q_deg")
      << joint_row("margin to hard limit (deg)", t, "min_margin_to_hard_limit_deg")
      << joint_row("end-stop peak torque (N m)", t, "end_stop_peak_torque_Nm")
      << joint_row("moved after power-off (deg)", t, "moved_after_power_off_deg");
  }
  h << "</table>\n<h2>Faults</h2>\n";
  const json faults = s.contains("faults") ? s["faults"] : json::array();
  if (faults.empty()) {
    h << "<p class=\"ok\">none</p>\n";
  } else {
    h << "<table>\n<tr><th>t (s)</th><th>code</th><th>name</th><th>joint</th><th>value</th></tr>\n";
    for (const json& f : faults) {
      h << "<tr class=\"fault\"><td>" << field(f, "t_s") << "</td><td>" << field(f, "code") << "</td><td>"
        << field(f, "name") << "</td><td>" << field(f, "joint") << "</td><td>" << field(f, "value") << "</td></tr>\n";
    }
    h << "</table>\n";
  }
  if (s.contains("timing") && s["timing"].is_object()) {
    const json& t = s["timing"];
    h << "<h2>Timing</h2>\n<p>period p50/p99/max " << field(t, "period_p50_us") << " / " << field(t, "period_p99_us")
      << " / " << field(t, "period_max_us") << " µs; compute p50/p99/max " << field(t, "compute_p50_us") << " / "
      << field(t, "compute_p99_us") << " / " << field(t, "compute_max_us") << " µs; missed slots "
      << field(t, "missed_slots") << "</p>\n";
  }
  if (!pngs.empty()) h << "<h2>Plots</h2>\n";
  for (const std::string& p : pngs) h << "<p><img src=\"" << escape(p) << "\" alt=\"" << escape(p) << "\" width=\"1100\"></p>\n";
  const json warnings = s.contains("warnings") ? s["warnings"] : json::array();
  if (!warnings.empty()) {
    h << "<h2>Warnings</h2>\n<ul>\n";
    for (const json& w : warnings) h << "<li>" << text(w) << "</li>\n";
    h << "</ul>\n";
  }
  h << "</body></html>\n";
  return h.str();
}

ReportResult write_report(const fs::path& dir, const ReportOptions& options) {
  ReportResult r;
  const std::string summary = read_file(dir / "summary.json");
  std::vector<std::string> pngs;
  const fs::path csv = dir / "telemetry.csv";
  if (options.plots) {
    if (!fs::exists(csv)) {
      r.warnings.push_back("no plots: " + csv.string() + " is not there");
    } else {
      for (const FigureSpec& f : report_figures()) {
        try {
          plot::render_png(figure_for(f.file), csv, dir / f.file, plot::RenderOptions{options.gnuplot});
          pngs.push_back(f.file);
          r.files.push_back((dir / f.file).string());
        } catch (const plot::PlotError& e) {
          r.warnings.push_back(std::string("plot ") + f.file + " not written: " + e.what());
        }
      }
    }
  }
  const fs::path page = dir / "report.html";
  sim::files::write_file_atomically(page, report_html(summary, pngs));
  r.files.push_back(page.string());
  return r;
}

}  // namespace llrr::tools::report
