#include "host_tools/faultcampaign/campaign.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "firmware/config/board_config.h"
#include "firmware/exercise/posture.h"
#include "host_tools/faultcampaign/process_pool.h"
#include "host_tools/plot/plot.h"
#include "sim/files/atomic_file.h"
#include "sim/world/world_yaml.h"

namespace llrr::tools::faultcampaign {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
constexpr double kDeg = 180.0 / std::numbers::pi;
// Start poses are drawn this far inside the soft limits: a start outside them is refused
// (correctly) and would only waste the session.
constexpr double kStartInsideSoftDeg = 3.0;

std::vector<std::string> yaml_files_in(const fs::path& dir) {
  std::vector<std::string> out;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return out;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (e.path().extension() == ".yaml") out.push_back(e.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::string own_directory() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string(".") : self.parent_path().string();
}

// `firmware --help`, read through a pipe (no shell).
std::string firmware_help(const std::string& firmware) {
  const fs::path tmp = fs::temp_directory_path() / ("llrr_faultcampaign_help_" + std::to_string(::getpid()));
  std::string text;
  run_jobs(
      1, 1, 30.0, [&](std::size_t) { return Job{{firmware, "--help"}, tmp.string()}; },
      [&](std::size_t, const ProcessEnd&) {});
  std::ifstream in(tmp);
  std::stringstream ss;
  ss << in.rdbuf();
  std::error_code ec;
  fs::remove(tmp, ec);
  return ss.str();
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string fmt(double v, const char* f = "%.6g") {
  char buf[48];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

std::string joined(const std::vector<std::string>& v, const char* sep) {
  std::string s;
  for (const std::string& x : v) s += (s.empty() ? "" : sep) + x;
  return s;
}

struct Row {
  SessionPlan plan;
  ProcessEnd end;
  SessionVerdict verdict;
  std::string command;
};

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  if (!in) return {};
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string last_line(const std::string& text) {
  std::string t = text;
  while (!t.empty() && (t.back() == '\n' || t.back() == '\r')) t.pop_back();
  const std::size_t nl = t.rfind('\n');
  return nl == std::string::npos ? t : t.substr(nl + 1);
}

std::string sessions_csv(const std::vector<Row>& rows) {
  std::string s =
      "session,seed,exercise,controller,world,patient,guidance_percent,start_q_deg,duration_s,patient_torque,faults,"
      "exit_code,outcome,first_fault,latency_ms,bound_ms,min_margin_deg,end_stop_peak_Nm,standstill,"
      "moved_after_power_off_deg,wall_s,reason,violations,command\n";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Row& r = rows[i];
    const SessionPlan& p = r.plan;
    std::vector<std::string> steps, faults, lat, bound;
    for (const PatientStep& st : p.patient_steps) steps.push_back(st.spec);
    for (const FaultOutcome& f : r.verdict.faults) {
      faults.push_back(f.spec);
      lat.push_back(!f.applied ? "not-applied" : f.latency_s ? fmt(*f.latency_s * 1e3, "%.3f") : "none");
      bound.push_back(f.bound_s ? fmt(*f.bound_s * 1e3, "%.3f") : "motion");
    }
    const std::string start = fmt(p.start_q_deg[0], "%.1f") + ";" + fmt(p.start_q_deg[1], "%.1f") + ";" +
                              fmt(p.start_q_deg[2], "%.1f");
    s += std::to_string(i) + "," + std::to_string(p.seed) + "," + csv_field(p.exercise) + "," + p.controller + "," +
         csv_field(p.world) + "," + csv_field(p.patient) + "," +
         (p.guidance_percent >= 0 ? fmt(p.guidance_percent, "%.0f") : std::string()) + "," + start + "," +
         fmt(p.duration_s, "%.1f") + "," + joined(steps, ";") + "," + joined(faults, ";") + "," +
         (r.end.timed_out || r.end.signal != 0 ? std::string() : std::to_string(r.end.exit_code)) + "," +
         r.verdict.outcome + "," + r.verdict.first_fault + "," + joined(lat, ";") + "," + joined(bound, ";") + "," +
         (r.verdict.min_margin_deg ? fmt(*r.verdict.min_margin_deg, "%.3f") : std::string()) + "," +
         fmt(r.verdict.end_stop_peak_Nm, "%.3f") + "," +
         (r.verdict.standstill ? (*r.verdict.standstill ? "yes" : "no") : "") + "," +
         (r.verdict.max_moved_after_off_deg ? fmt(*r.verdict.max_moved_after_off_deg, "%.3f") : std::string()) + "," +
         fmt(r.end.wall_s, "%.3f") + "," + csv_field(r.verdict.reason) + "," + csv_field(joined(r.verdict.violations, "; ")) + "," + csv_field(r.command) +
         "\n";
  }
  return s;
}

json summary(const CampaignOptions& o, const std::vector<Row>& rows, double wall_s) {
  struct KindTotals {
    std::size_t injected = 0, applied = 0, detected = 0, late_or_missed = 0;
    double max_latency_s = 0.0;
    std::optional<double> bound_s;
  };
  std::map<std::string, KindTotals> kinds;
  std::map<std::string, std::size_t> outcomes;
  json violating = json::array();
  std::optional<double> min_margin;
  double max_contact = 0.0, max_moved_off = 0.0;
  std::size_t standstill_no = 0, standstill_yes = 0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Row& r = rows[i];
    ++outcomes[r.verdict.outcome];
    for (std::size_t k = 0; k < r.plan.faults.size() && k < r.verdict.faults.size(); ++k) {
      KindTotals& t = kinds[fault_kind_name(r.plan.faults[k].kind)];
      const FaultOutcome& f = r.verdict.faults[k];
      ++t.injected;
      if (f.applied) ++t.applied;
      if (f.latency_s) {
        ++t.detected;
        t.max_latency_s = std::max(t.max_latency_s, *f.latency_s);
      }
      if (f.bound_s) t.bound_s = std::max(t.bound_s.value_or(0.0), *f.bound_s);
      if (f.applied && f.bound_s && (!f.latency_s || *f.latency_s > *f.bound_s + 1e-9)) ++t.late_or_missed;
    }
    if (r.verdict.min_margin_deg) min_margin = std::min(min_margin.value_or(1e9), *r.verdict.min_margin_deg);
    max_contact = std::max(max_contact, r.verdict.end_stop_peak_Nm);
    max_moved_off = std::max(max_moved_off, r.verdict.max_moved_after_off_deg.value_or(0.0));
    if (r.verdict.standstill) ++(*r.verdict.standstill ? standstill_yes : standstill_no);
    if (!r.verdict.violations.empty()) {
      violating.push_back({{"session", i}, {"seed", r.plan.seed}, {"violations", r.verdict.violations}, {"command", r.command}});
    }
  }
  json k = json::object();
  for (const auto& [name, t] : kinds) {
    k[name] = {{"injected", t.injected},
               {"applied", t.applied},
               {"detected", t.detected},
               {"max_latency_s", t.detected > 0 ? json(t.max_latency_s) : json(nullptr)},
               {"latency_bound_s", t.bound_s ? json(*t.bound_s) : json(nullptr)},
               {"late_or_missed", t.late_or_missed}};
  }
  return {{"board", o.board},
          {"seed", o.seed},
          {"sessions", rows.size()},
          {"jobs", o.jobs},
          {"observe_after_fault_s", o.observe_after_fault_s},
          {"wall_s", wall_s},
          {"outcomes", outcomes},
          {"fault_types", k},
          {"min_margin_to_hard_limit_deg", min_margin ? json(*min_margin) : json(nullptr)},
          {"max_end_stop_peak_torque_Nm", max_contact},
          {"max_moved_after_power_off_deg", max_moved_off},
          {"standstill", {{"reached", standstill_yes}, {"not_reached", standstill_no}}},
          {"violations", violating.size()},
          {"violating_sessions", violating}};
}

void write_plot(const fs::path& dir, const std::vector<Row>& rows) {
  std::string csv = "session,latency_ms,min_margin_deg\n";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    double lat = std::nan("");
    for (const FaultOutcome& f : rows[i].verdict.faults) {
      if (f.latency_s) lat = std::isnan(lat) ? *f.latency_s * 1e3 : std::max(lat, *f.latency_s * 1e3);
    }
    const double m = rows[i].verdict.min_margin_deg.value_or(std::nan(""));
    csv += std::to_string(i) + "," + (std::isnan(lat) ? "NaN" : fmt(lat)) + "," + (std::isnan(m) ? "NaN" : fmt(m)) + "\n";
  }
  sim::files::write_file_atomically(dir / "campaign.csv", csv);
  plot::Figure fig;
  fig.title = "fault campaign: detection latency and margin to the hard limits";
  fig.time_column = "session";
  fig.x_label = "session";
  fig.panels = {{"detection latency (ms)", {{"latency_ms", "worst injected fault", true}}},
                {"min margin to a hard limit (deg)", {{"min_margin_deg", "true angle, worst joint", true}}}};
  plot::render_png(fig, dir / "campaign.csv", dir / "campaign.png");
}

}  // namespace

CampaignSpace campaign_space(const CampaignOptions& o, LatencyContext& latency) {
  const firmware::BoardConfig board = firmware::load_board_config(o.board);
  if (board.backend.type != "plant") {
    throw std::runtime_error(o.board + ": backend.type is '" + board.backend.type +
                             "': the campaign needs the plant backend (it judges sessions by the plant's truth)");
  }
  const fs::path board_dir = fs::path(o.board).parent_path();
  CampaignSpace s;
  s.firmware = o.firmware.empty() ? own_directory() + "/llrr-firmware" : o.firmware;
  if (::access(s.firmware.c_str(), X_OK) != 0) throw std::runtime_error("cannot run " + s.firmware + " (--firmware)");
  if (o.observe_after_fault_s > 0.0) {
    // Every session would be refused for an unknown option: say so once instead.
    const std::string help = firmware_help(s.firmware);
    if (help.find("--observe-after-fault") == std::string::npos) {
      throw std::runtime_error(s.firmware + " has no --observe-after-fault option (an older llrr-firmware?)");
    }
  }
  s.board = o.board;
  s.exercises = o.exercises;
  if (s.exercises.empty()) {
    s.exercises = {"cpm-knee", "cpm-ankle"};
    for (const std::string& f : yaml_files_in(board_dir / "exercises")) s.exercises.push_back(f);
  }
  s.controllers = o.controllers.empty() ? std::vector<std::string>{"pid", "computed-torque", "impedance"} : o.controllers;
  s.worlds = o.worlds;
  if (!board.commissioning) {
    s.patients.push_back("");
    for (const std::string& f : yaml_files_in(board_dir.parent_path() / "patients")) s.patients.push_back(f);
  }
  s.joint_sensors = board.joint_sensors.has_value();
  if (board.joint_sensors) s.joint_sensor_tolerance_deg = board.joint_sensors->tolerance_rad * kDeg;
  s.overruns_threshold = board.limits.max_consecutive_overruns;
  s.observe_after_fault_s = o.observe_after_fault_s;

  const std::optional<firmware::Posture> posture = firmware::Posture::from_name(board.posture);
  firmware::Vec3 centre = posture ? posture->to_model_rad(firmware::Vec3::Zero()) : firmware::Vec3::Zero();
  if (board.backend.plant.initial_q_rad) {
    for (int j = 0; j < 3; ++j) centre[j] = (*board.backend.plant.initial_q_rad)[static_cast<std::size_t>(j)];
  }
  latency.period_s = 1.0 / board.loop.rate_hz;
  latency.overruns_threshold = board.limits.max_consecutive_overruns;
  if (!board.backend.plant.world.empty()) {
    const sim::World w = sim::load_world(board.backend.plant.world);
    if (w.start.given) {
      for (int j = 0; j < 3; ++j) centre[j] = w.start.q_rad[static_cast<std::size_t>(j)];
    }
    latency.joint_sensor_period_s = std::max({w.joint_sensors[0].period_s, w.joint_sensors[1].period_s,
                                              w.joint_sensors[2].period_s});
  }
  for (std::size_t j = 0; j < 3; ++j) {
    const auto e = static_cast<Eigen::Index>(j);
    s.start_centre_deg[j] = centre[e] * kDeg;
    s.start_min_deg[j] = board.limits.joints[j].soft_min_rad * kDeg + kStartInsideSoftDeg;
    s.start_max_deg[j] = board.limits.joints[j].soft_max_rad * kDeg - kStartInsideSoftDeg;
  }
  return s;
}

CampaignTotals run_campaign(const CampaignOptions& o) {
  LatencyContext latency;
  const CampaignSpace space = campaign_space(o, latency);
  const fs::path out(o.out_dir);
  fs::create_directories(out / "sessions");
  std::vector<Row> rows(o.sessions);
  const auto t0 = std::chrono::steady_clock::now();
  std::size_t finished = 0, violating = 0;
  auto session_dir = [&](std::size_t i) {
    char name[32];
    std::snprintf(name, sizeof name, "%06zu", i);
    return out / "sessions" / name;
  };
  run_jobs(
      o.sessions, o.jobs, o.timeout_s,
      [&](std::size_t i) {
        Row& r = rows[i];
        r.plan = draw_session(space, session_seed(o.seed, i));
        const fs::path dir = session_dir(i);
        fs::remove_all(dir);
        fs::create_directories(dir);
        r.command = shell_command(r.plan.argv, dir.string());
        Job job{r.plan.argv, (dir / "output.txt").string()};
        job.argv.insert(job.argv.end(), {"--out", dir.string()});
        return job;
      },
      [&](std::size_t i, const ProcessEnd& end) {
        Row& r = rows[i];
        r.end = end;
        const fs::path dir = session_dir(i);
        r.verdict = check_session(r.plan, end, read_text(dir / "summary.json"), latency);
        if (r.verdict.reason.empty() && r.verdict.outcome != "completed") r.verdict.reason = last_line(read_text(dir / "output.txt"));
        ++finished;
        if (!r.verdict.violations.empty()) {
          ++violating;
          std::printf("VIOLATION session %zu (seed %llu): %s\n  reproduce: %s\n", i,
                      static_cast<unsigned long long>(r.plan.seed), joined(r.verdict.violations, "; ").c_str(),
                      r.command.c_str());
        } else if (!o.keep_all) {
          std::error_code ec;
          fs::remove_all(dir, ec);
        }
        if (finished % 100 == 0 || finished == o.sessions) {
          std::printf("%zu/%zu sessions, %zu violating\n", finished, o.sessions, violating);
        }
        std::fflush(stdout);
      });
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  sim::files::write_file_atomically(out / "sessions.csv", sessions_csv(rows));
  sim::files::write_file_atomically(out / "summary.json", summary(o, rows, wall_s).dump(2) + "\n");
  std::printf("wrote %s\nwrote %s\n", (out / "sessions.csv").c_str(), (out / "summary.json").c_str());
  if (o.plots) {
    try {
      write_plot(out, rows);
      std::printf("wrote %s\n", (out / "campaign.png").c_str());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "llrr-faultcampaign: warning: no plot: %s\n", e.what());
    }
  }
  if (!o.keep_all && violating == 0) {
    std::error_code ec;
    fs::remove(out / "sessions", ec);  // empty when nothing violated
  }
  return {o.sessions, violating, wall_s};
}

}  // namespace llrr::tools::faultcampaign
