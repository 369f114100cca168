#include "firmware/app/session_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "firmware/app/session_records.h"
#include "firmware/telemetry/telemetry_csv.h"
#include "sim/files/atomic_file.h"

namespace llrr::firmware {
namespace {

using nlohmann::json;
namespace files = llrr::sim::files;

json joint_array(const std::array<double, 3>& v) { return json::array({v[0], v[1], v[2]}); }

json optional_number(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }
json optional_joint_array(const std::array<std::optional<double>, 3>& v) {
  return json::array({optional_number(v[0]), optional_number(v[1]), optional_number(v[2])});
}

// The records around every fault: telemetry.csv's columns after a `window` number (1, 2...).
void write_fault_windows_csv(const std::filesystem::path& path, const SessionResult& r) {
  files::AtomicFile f(path, 1 << 20);
  f.write("window," + telemetry_csv_header() + "\n");
  char row[kTelemetryCsvRowMaxChars + 16];
  std::size_t window = 0;
  for (const TelemetryRecord& rec : r.fault_window) {
    while (window + 1 < r.fault_windows.size() && rec.t_s >= r.fault_windows[window + 1].first) ++window;
    const int n = std::snprintf(row, 16, "%zu,", window + 1);
    const std::size_t len = static_cast<std::size_t>(n) + format_telemetry_csv_row(row + n, rec);
    f.write(std::string_view(row, len));
  }
  f.commit();
}

// The profile as used: its file and values (anatomical degrees, as in the file).
// What the backend's stop() achieved: joints that did not confirm disabled, by name.
json shutdown_json(const hal::CanShutdownReport& s) {
  if (!s.ran) return nullptr;
  json unconfirmed = json::array();
  for (std::size_t j = 0; j < hal::kJointCount; ++j) {
    if ((s.unconfirmed_mask >> j) & 1u) unconfirmed.push_back(hal::kJointNames[j]);
  }
  return json{{"disable_commands", s.disable_commands},
              {"unconfirmed", unconfirmed},
              {"nmt_stop_sent", s.nmt_stop_sent}};
}

// summary.json's `drives`: each drive's identity as read by SDO at start-up (1018h).
json drives_json(const hal::CanBusReport& c) {
  json a = json::array();
  for (std::size_t j = 0; j < hal::kJointCount; ++j) {
    const hal::DriveIdentity& d = c.drives[j];
    if (!d.read) continue;
    a.push_back(json{{"joint", hal::kJointNames[j]},
                     {"node_id", d.node_id},
                     {"vendor_id", d.vendor_id},
                     {"product_code", d.product_code},
                     {"revision", d.revision},
                     {"serial", d.serial}});
  }
  return a;
}

// summary.json's `can` block (schema: firmware/README.md); keys are stable, indices are
// hal::DecodeResult's stable numbers.
json can_json(const hal::CanBusReport& c) {
  static constexpr const char* kRejected[] = {nullptr,         "unknown_id",   "bad_length", "out_of_range",
                                              "reserved_bits", "inconsistent", "unsupported", "wrong_kind"};
  json rejected = json::object();
  for (std::size_t i = 1; i < c.decode.size(); ++i) rejected[kRejected[i]] = c.decode[i];
  return json{
      {"decode_accepted", c.decode[0]},
      {"decode_rejected", rejected},
      {"rx_formats", {{"extended_29bit", c.rx_extended}, {"remote_rtr", c.rx_remote}, {"fd", c.rx_fd}}},
      {"error_frames",
       {{"total", c.error_frames},
        {"bus_off", c.err_bus_off},
        {"no_ack", c.err_no_ack},
        {"lost_arbitration", c.err_lost_arbitration},
        {"error_warning", c.err_warning},
        {"error_passive", c.err_passive},
        {"protocol", c.err_protocol},
        {"controller", c.err_controller},
        {"transceiver", c.err_transceiver},
        {"tx_timeout", c.err_tx_timeout},
        {"restarted", c.err_restarted},
        {"other", c.err_other}}},
      {"max_tx_error_count", c.max_tx_error_count},
      {"max_rx_error_count", c.max_rx_error_count},
      {"bus_state", hal::can_bus_state_name(c.bus_state)},
      {"worst_bus_state", hal::can_bus_state_name(c.worst_bus_state)},
      {"bus_state_changes", c.bus_state_changes},
      {"rx_overflows", c.rx_overflows},
      {"tx_frames", c.tx_frames},
      {"tx_drops", c.tx_drops},
      {"tx_retries", c.tx_retries},
      {"tx_errors", c.tx_errors},
      {"round_trip", {{"count", c.round_trips},
                      {"p50_us", c.round_trip_p50_us},
                      {"p99_us", c.round_trip_p99_us},
                      {"max_us", c.round_trip_max_us}}},
      {"shutdown", shutdown_json(c.shutdown)}};
}

json patient_json(const std::optional<PatientProfile>& p) {
  if (!p) return nullptr;
  // Back to the file's degrees, to the nanodegree (the round trip through radians is not exact).
  auto deg = [](double rad) { return std::round(rad * 180.0 / 3.14159265358979323846 * 1e9) / 1e9; };
  json rom, speed;
  for (std::size_t j = 0; j < 3; ++j) {
    rom[hal::kJointNames[j]] = {{"min", deg(p->rom_rad[j].min_rad)}, {"max", deg(p->rom_rad[j].max_rad)}};
    speed[hal::kJointNames[j]] = deg(p->velocity_max_rad_s[j]);
  }
  return {{"path", p->file}, {"name", p->name}, {"height_m", p->height_m}, {"mass_kg", p->mass_kg},
          {"sex", p->sex == sim::Sex::kFemale ? "female" : "male"}, {"side", p->side}, {"rom_deg", rom},
          {"velocity_max_deg_s", speed}};
}

}  // namespace

std::string summary_json(const SessionResult& r) {
  json j;
  j["exercise"] = r.exercise;
  j["controller"] = r.controller;
  j["board"] = r.board;
  j["backend"] = r.backend;
  j["end"] = session_end_name(r.end);
  j["exit_code"] = r.exit_code();
  j["reason"] = r.reason;
  j["final_state"] = safety_state_name(r.final_state);
  j["cycles"] = r.cycles;
  j["overruns"] = r.overruns;
  j["duration_s"] = r.duration_s;
  j["rate_hz"] = r.rate_hz;
  j["realtime"] = r.realtime;
  j["joints"] = json::array({"hip", "knee", "ankle"});
  j["rms_error_deg"] = joint_array(r.rms_error_deg);
  j["max_error_deg"] = joint_array(r.max_error_deg);
  j["tracking_samples"] = r.tracking_samples;
  j["peak_current_A"] = joint_array(r.peak_current_A);
  j["max_abs_angle_deg"] = joint_array(r.max_abs_angle_deg);
  j["start_step_deg"] = joint_array(r.start_step_deg);
  j["peak_winding_estimate_C"] = joint_array(r.peak_winding_estimate_C);
  j["patient"] = patient_json(r.patient);
  j["referencing"] = r.referencing ? json{{"method", r.referencing->method},
                                          {"t_s", r.referencing->t_s},
                                          {"ok", r.referencing->ok},
                                          {"failure", r.referencing->failure.empty()
                                                          ? json(nullptr)
                                                          : json(r.referencing->failure)},
                                          {"failure_joint", r.referencing->failure_joint >= 0
                                                                ? json(hal::kJointNames[static_cast<std::size_t>(
                                                                      r.referencing->failure_joint)])
                                                                : json(nullptr)}}
                                   : json(nullptr);
  json faults = json::array();
  for (const SessionFault& f : r.faults) {
    faults.push_back({{"code", static_cast<int>(f.code)},
                      {"name", fault_name(f.code)},
                      {"joint", f.joint >= 0 ? json(hal::kJointNames[static_cast<std::size_t>(f.joint)]) : json(nullptr)},
                      {"t_s", f.t_s},
                      {"value", f.value},
                      // The stop category the supervisor applied and the code's scope
                      // (firmware/safety/README.md); a joint-scope code recorded without a
                      // joint acted on all joints.
                      {"category", static_cast<int>(f.category)},
                      {"scope", fault_scope(f.code) == FaultScope::kFaultyJoint && f.joint >= 0 ? "joint" : "all"},
                      // Codes 21/24/25 on a board with joint sensors: the channel the data show
                      // failed (the joint then held on the other), or why they cannot tell.
                      {"diagnosis", f.diagnosis == ChannelDiagnosis::kNotApplicable
                                        ? json(nullptr)
                                        : json(channel_diagnosis_name(f.diagnosis))},
                      {"failed_channel", channel_named(f.diagnosis) == PositionChannel::kNone
                                             ? json(nullptr)
                                             : json(position_channel_name(channel_named(f.diagnosis)))}});
  }
  j["faults"] = faults;
  json inj = json::array();
  for (const InjectionOutcome& i : r.injections) {
    inj.push_back({{"spec", i.spec}, {"t_inject_s", optional_number(i.t_inject_s)}, {"t_detect_s", optional_number(i.t_detect_s)}});
  }
  j["injections"] = inj;
  if (r.backend == "plant") {
    j["world"] = r.world.empty() ? json(nullptr) : json(r.world);
    if (r.truth) {
      const PlantTruth& t = *r.truth;
      j["truth"] = {{"min_q_deg", joint_array(t.min_q_deg)},
                    {"max_q_deg", joint_array(t.max_q_deg)},
                    {"final_q_deg", joint_array(t.final_q_deg)},
                    {"end_stop_peak_torque_Nm", joint_array(t.end_stop_peak_torque_Nm)},
                    {"peak_winding_temp_C", t.peak_winding_temp_C ? joint_array(*t.peak_winding_temp_C) : json(nullptr)},
                    {"standstill", {{"reached", t.standstill_reached}, {"at_s", t.standstill_reached ? json(t.standstill_at_s) : json(nullptr)}}},
                    {"moved_after_power_off_deg", optional_joint_array(t.moved_after_power_off_deg)},
                    {"min_margin_to_hard_limit_deg",
                     t.min_margin_to_hard_limit_deg ? joint_array(*t.min_margin_to_hard_limit_deg) : json(nullptr)}};
    }
  }
  j["timing"] = {{"period_p50_us", r.timing.period_p50_us},   {"period_p99_us", r.timing.period_p99_us},
                 {"period_max_us", r.timing.period_max_us},   {"compute_p50_us", r.timing.compute_p50_us},
                 {"compute_p99_us", r.timing.compute_p99_us}, {"compute_max_us", r.timing.compute_max_us},
                 {"max_consecutive_overruns", r.timing.max_consecutive_overruns},
                 {"missed_slots", r.timing.missed_slots},
                 {"max_missed_in_window", r.timing.max_missed_in_window},
                 {"dt_clamped_cycles", r.timing.dt_clamped_cycles}};
  json intervals = json::array();
  for (const DropInterval& d : r.telemetry_dropped_intervals) intervals.push_back({d.t_first_s, d.t_last_s, d.records});
  json windows = json::array();
  for (const auto& [t0, t1] : r.fault_windows) windows.push_back({t0, t1});
  j["telemetry"] = {{"written", r.telemetry_written},
                    {"dropped", r.telemetry_dropped},
                    {"dropped_intervals", intervals},
                    {"ring_capacity", r.telemetry_ring_capacity},
                    {"fault_windows", {{"file", r.fault_window.empty() ? json(nullptr) : json("fault_windows.csv")},
                                       {"windows", windows},
                                       {"records", r.fault_window.size()},
                                       {"lost", r.fault_window_lost}}}};
  j["can"] = r.can ? can_json(*r.can) : json(nullptr);
  j["drives"] = r.can ? drives_json(*r.can) : json(nullptr);
  j["warnings"] = r.warnings;
  return j.dump(2) + "\n";
}

void write_session_files(const std::string& dir, SessionResult& r) {
  const std::filesystem::path d(dir);
  if (!r.fault_window.empty()) {
    const std::filesystem::path fw = d / "fault_windows.csv";
    try {
      write_fault_windows_csv(fw, r);
      r.files.push_back(fw.string());
    } catch (const files::FileError& e) {
      files::remove_stale(fw);
      note_write_failure(r, e.what());
    }
  }
  const std::filesystem::path summary = d / "summary.json";
  try {
    files::write_file_atomically(summary, summary_json(r));
    r.files.push_back(summary.string());
  } catch (const files::FileError& e) {
    files::remove_stale(summary);
    note_write_failure(r, e.what());
  }
}

std::string format_session_report(const SessionResult& r) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(3);
  s << "session " << session_end_name(r.end) << ": " << r.exercise << " with " << r.controller << " on board "
    << r.board << " (" << r.backend << (r.realtime ? ", real time" : ", virtual time") << ")\n";
  s << "  cycles " << r.cycles << " (" << r.duration_s << " s at " << r.rate_hz << " Hz), overruns " << r.overruns
    << ", final state " << safety_state_name(r.final_state) << "\n";
  s << "  tracking error deg  hip/knee/ankle: rms " << r.rms_error_deg[0] << " / " << r.rms_error_deg[1] << " / "
    << r.rms_error_deg[2] << ", max " << r.max_error_deg[0] << " / " << r.max_error_deg[1] << " / "
    << r.max_error_deg[2] << "\n";
  s << "  peak current A " << r.peak_current_A[0] << " / " << r.peak_current_A[1] << " / " << r.peak_current_A[2]
    << "\n";
  s << "  period us p50/p99/max " << r.timing.period_p50_us << " / " << r.timing.period_p99_us << " / "
    << r.timing.period_max_us << "; compute us p50/p99/max " << r.timing.compute_p50_us << " / "
    << r.timing.compute_p99_us << " / " << r.timing.compute_max_us << "\n";
  if (r.can) {
    const hal::CanBusReport& c = *r.can;
    std::uint64_t rejected = 0;
    for (std::size_t i = 1; i < c.decode.size(); ++i) rejected += c.decode[i];
    s << "  can: bus " << hal::can_bus_state_name(c.bus_state) << " (worst " << hal::can_bus_state_name(c.worst_bus_state)
      << ", " << c.bus_state_changes << " changes); error frames " << c.error_frames << " (bus-off " << c.err_bus_off
      << ", no-ack " << c.err_no_ack << ", warning " << c.err_warning << ", passive " << c.err_passive << ", protocol "
      << c.err_protocol << ", lost arbitration " << c.err_lost_arbitration << ")\n";
    s << "  can: tx " << c.tx_frames << " frames, " << c.tx_drops << " dropped, " << c.tx_errors << " errors; rx "
      << c.decode[0] << " accepted, " << rejected << " rejected (29-bit " << c.rx_extended << ", rtr " << c.rx_remote
      << ", fd " << c.rx_fd << "), " << c.rx_overflows << " overflows; round trip us p50/p99/max "
      << c.round_trip_p50_us << " / " << c.round_trip_p99_us << " / " << c.round_trip_max_us << " (" << c.round_trips
      << ")\n";
    for (std::size_t j = 0; j < hal::kJointCount; ++j) {
      const hal::DriveIdentity& d = c.drives[j];
      if (!d.read) continue;
      char line[160];
      std::snprintf(line, sizeof line,
                    "  drive %s: node %u, vendor 0x%08X, product 0x%08X, revision 0x%08X, serial %u\n",
                    hal::kJointNames[j], static_cast<unsigned>(d.node_id), d.vendor_id, d.product_code, d.revision,
                    d.serial);
      s << line;
    }
    if (c.shutdown.ran && (c.shutdown.unconfirmed_mask != 0 || !c.shutdown.nmt_stop_sent)) {
      s << "  can: SHUTDOWN UNCONFIRMED:";
      for (std::size_t j = 0; j < hal::kJointCount; ++j) {
        if ((c.shutdown.unconfirmed_mask >> j) & 1u) s << " " << hal::kJointNames[j] << " not confirmed disabled;";
      }
      s << (c.shutdown.nmt_stop_sent ? " NMT stop sent" : " NMT stop NOT sent") << " after "
        << c.shutdown.disable_commands << " disabled commands\n";
    }
  }
  s << "  telemetry records " << r.telemetry_written << ", dropped " << r.telemetry_dropped << "\n";
  if (const std::string loss = describe_telemetry_loss(r); !loss.empty()) s << "  TELEMETRY LOST: " << loss << "\n";
  for (const auto& [t0, t1] : r.fault_windows) s << "  fault window " << t0 << " .. " << t1 << " s kept\n";
  for (const SessionFault& f : r.faults) {
    s << "  fault " << fault_name(f.code) << " (" << static_cast<int>(f.code) << ")"
      << (f.joint >= 0 ? std::string(" on ") + hal::kJointNames[static_cast<std::size_t>(f.joint)] : std::string())
      << " at t = " << f.t_s << " s\n";
  }
  for (const InjectionOutcome& i : r.injections) {
    s << "  injected " << i.spec << ": at " << (i.t_inject_s ? std::to_string(*i.t_inject_s) : "never")
      << " s, detected " << (i.t_detect_s ? std::to_string(*i.t_detect_s) + " s" : "never") << "\n";
  }
  for (const std::string& f : r.files) s << "  wrote " << f << "\n";
  return s.str();
}

}  // namespace llrr::firmware
