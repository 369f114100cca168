#include "host_tools/faultcampaign/campaign_plan.h"

#include <algorithm>
#include <cstdio>
#include <random>

namespace llrr::tools::faultcampaign {
namespace {

constexpr std::array<const char*, 3> kJoints{"hip", "knee", "ankle"};

std::string fixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

class Draw {
 public:
  explicit Draw(std::uint64_t seed) : rng_(seed) {}
  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }
  int integer(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }
  bool chance(double p) { return uniform(0.0, 1.0) < p; }
  template <class T>
  const T& pick(const std::vector<T>& v) {
    return v[static_cast<std::size_t>(integer(0, static_cast<int>(v.size()) - 1))];
  }

 private:
  std::mt19937_64 rng_;
};

std::vector<FaultKind> drawable_kinds(const CampaignSpace& s) {
  std::vector<FaultKind> k{FaultKind::kEncoderJump, FaultKind::kEncoderFreeze, FaultKind::kDriveFault,
                           FaultKind::kOvercurrent, FaultKind::kEstop,         FaultKind::kOverruns,
                           FaultKind::kStall};
  if (s.joint_sensors) {
    k.push_back(FaultKind::kJointSensorStuck);
    k.push_back(FaultKind::kJointSensorJump);
    k.push_back(FaultKind::kJointSensorNoise);
  }
  return k;
}

DrawnFault draw_fault(const CampaignSpace& s, Draw& d, double duration_s) {
  DrawnFault f;
  f.kind = d.pick(drawable_kinds(s));
  f.t_s = std::round(d.uniform(0.5, std::max(0.6, duration_s - 0.3)) * 1000.0) / 1000.0;
  const bool per_joint = f.kind != FaultKind::kEstop && f.kind != FaultKind::kOverruns && f.kind != FaultKind::kStall;
  if (per_joint) f.joint = d.integer(0, 2);
  std::string at = "@";
  at += fixed(f.t_s, 3);
  const std::string name = fault_kind_name(f.kind);
  switch (f.kind) {
    case FaultKind::kOverruns:
      f.count = d.integer(s.overruns_threshold, 3 * s.overruns_threshold);
      f.spec = name + ":" + std::to_string(f.count) + at;
      break;
    case FaultKind::kStall:
      f.count = d.integer(20, 150);
      f.spec = name + ":" + std::to_string(f.count) + at;
      break;
    case FaultKind::kJointSensorJump: {
      const double mag = d.uniform(3.0 * s.joint_sensor_tolerance_deg, std::max(15.0, 4.0 * s.joint_sensor_tolerance_deg));
      f.value_deg = std::round((d.chance(0.5) ? mag : -mag) * 100.0) / 100.0;
      f.spec = name + ":" + kJoints[static_cast<std::size_t>(f.joint)] + ":" + fixed(f.value_deg, 2) + at;
      break;
    }
    case FaultKind::kJointSensorNoise:
      f.value_deg = std::round(d.uniform(0.2, 2.0) * 100.0) / 100.0;
      f.spec = name + ":" + kJoints[static_cast<std::size_t>(f.joint)] + ":" + fixed(f.value_deg, 2) + at;
      break;
    case FaultKind::kEstop:
      f.spec = name + at;
      break;
    default:
      f.spec = name + ":" + kJoints[static_cast<std::size_t>(f.joint)] + at;
      break;
  }
  return f;
}

}  // namespace

const char* fault_kind_name(FaultKind k) noexcept {
  switch (k) {
    case FaultKind::kEncoderJump: return "encoder-jump";
    case FaultKind::kEncoderFreeze: return "encoder-freeze";
    case FaultKind::kDriveFault: return "drive-fault";
    case FaultKind::kOvercurrent: return "overcurrent";
    case FaultKind::kEstop: return "estop";
    case FaultKind::kOverruns: return "overruns";
    case FaultKind::kStall: return "stall";
    case FaultKind::kJointSensorStuck: return "joint-sensor-stuck";
    case FaultKind::kJointSensorJump: return "joint-sensor-jump";
    case FaultKind::kJointSensorNoise: return "joint-sensor-noise";
  }
  return "?";
}

std::uint64_t session_seed(std::uint64_t campaign_seed, std::uint64_t index) noexcept {
  std::uint64_t z = campaign_seed + (index + 1) * 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

SessionPlan draw_session(const CampaignSpace& s, std::uint64_t seed) {
  Draw d(seed);
  SessionPlan p;
  p.seed = seed;
  p.exercise = d.pick(s.exercises);
  p.controller = d.pick(s.controllers);
  if (!s.worlds.empty()) p.world = d.pick(s.worlds);
  if (!s.patients.empty()) p.patient = d.pick(s.patients);
  if (p.controller == "impedance") p.guidance_percent = std::round(d.uniform(0.0, 100.0));
  for (std::size_t j = 0; j < 3; ++j) {
    const double lo = std::max(s.start_min_deg[j], s.start_centre_deg[j] - s.start_range_deg);
    const double hi = std::min(s.start_max_deg[j], s.start_centre_deg[j] + s.start_range_deg);
    p.start_q_deg[j] = std::round((hi > lo ? d.uniform(lo, hi) : s.start_centre_deg[j]) * 10.0) / 10.0;
  }
  p.duration_s = std::round(d.uniform(s.duration_min_s, s.duration_max_s) * 10.0) / 10.0;
  if (d.chance(0.5)) {
    PatientStep st;
    st.joint = d.integer(0, 2);
    const double mag = d.uniform(1.0, s.patient_torque_max_Nm);
    st.torque_Nm = std::round((d.chance(0.5) ? mag : -mag) * 100.0) / 100.0;
    st.t_s = std::round(d.uniform(0.3, p.duration_s) * 1000.0) / 1000.0;
    st.spec = std::string(kJoints[static_cast<std::size_t>(st.joint)]) + ":" + fixed(st.torque_Nm, 2) + "@" + fixed(st.t_s, 3);
    p.patient_steps.push_back(st);
  }
  const int n_faults = d.integer(0, 2);
  for (int k = 0; k < n_faults; ++k) p.faults.push_back(draw_fault(s, d, p.duration_s));

  auto& a = p.argv;
  a = {s.firmware, "--board", s.board, "--exercise", p.exercise, "--controller", p.controller};
  if (!p.world.empty()) a.insert(a.end(), {"--world", p.world});
  if (!p.patient.empty()) a.insert(a.end(), {"--patient", p.patient});
  if (p.guidance_percent >= 0.0) a.insert(a.end(), {"--guidance", fixed(p.guidance_percent, 0)});
  a.insert(a.end(), {"--start-q-deg", fixed(p.start_q_deg[0], 1) + "," + fixed(p.start_q_deg[1], 1) + "," +
                                          fixed(p.start_q_deg[2], 1)});
  a.insert(a.end(), {"--duration", fixed(p.duration_s, 1)});
  for (const PatientStep& st : p.patient_steps) a.insert(a.end(), {"--patient-torque", st.spec});
  for (const DrawnFault& f : p.faults) a.insert(a.end(), {"--inject", f.spec});
  if (s.observe_after_fault_s > 0.0) a.insert(a.end(), {"--observe-after-fault", fixed(s.observe_after_fault_s, 2)});
  a.push_back("--no-plots");
  return p;
}

std::string shell_command(const std::vector<std::string>& argv, const std::string& out_dir) {
  auto quote = [](const std::string& w) {
    const bool plain = !w.empty() && std::all_of(w.begin(), w.end(), [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) || std::string_view("-_./:@,=+").find(c) != std::string_view::npos;
    });
    if (plain) return w;
    std::string q = "'";
    for (char c : w) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
  };
  std::string cmd;
  for (const std::string& w : argv) {
    if (!cmd.empty()) cmd += ' ';
    cmd += quote(w);
  }
  return cmd + " --out " + quote(out_dir);
}

}  // namespace llrr::tools::faultcampaign
