// Closed loop on the simulated plant: estimator (4096 x 19 quantisation) -> controller ->
// 1 kHz zero-order hold -> plant (RK4, 0.1 ms). The exercises are the brief's: cpm-knee
// (knee 0 -> 60 -> 0 deg, minimum jerk at a mean 30 deg/s) and a 0.5 Hz gait-like cycle
// (hip +-20, knee 0..60, ankle +-15 deg), in the supine posture (the boards' default) and
// seated. Targets (computed torque): cpm-knee RMS < 0.5 deg and max < 1.5 deg per joint,
// gait RMS < 1 deg per joint.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>
#include <string>

#include "firmware/control/computed_torque_controller.h"
#include "firmware/control/impedance_controller.h"
#include "firmware/control/pid_controller.h"
#include "firmware/estimation/joint_estimator.h"
#include "firmware/exercise/posture.h"
#include "sim/plant/plant.h"

namespace llrr::firmware {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;
constexpr double kDt = 1e-3;

using RefFn = std::function<Reference(double)>;

double n_pre_time(double preroll_s) { return static_cast<double>(std::lround(preroll_s / kDt)) * kDt; }

struct Figures {
  Vec3 rms_deg = Vec3::Zero();
  Vec3 max_deg = Vec3::Zero();
  int saturated_cycles = 0;
  bool non_finite = false;
};

std::string text(const Figures& f) {
  char b[200];
  std::snprintf(b, sizeof b, "rms [%.3f %.3f %.3f] deg, max [%.3f %.3f %.3f] deg, saturated %d cycles",
                f.rms_deg[0], f.rms_deg[1], f.rms_deg[2], f.max_deg[0], f.max_deg[1], f.max_deg[2],
                f.saturated_cycles);
  return b;
}

// Ideal encoder + current sensor of the plant's state, as the drives would report it.
hal::Feedback sense(const sim::PlantState& x, const JointEstimator& est) {
  hal::Feedback fb;
  for (std::size_t j = 0; j < 3; ++j) {
    const int k = static_cast<int>(j);
    const double c = std::floor(x.q_rad[k] / est.rad_per_count(j));
    fb.joints[j].encoder_counts =
        static_cast<std::int32_t>(static_cast<std::uint32_t>(static_cast<std::uint64_t>(static_cast<std::int64_t>(c))));
    fb.joints[j].current_A = static_cast<float>(x.i_A[k]);
    fb.joints[j].fresh = true;
  }
  return fb;
}

// Runs `preroll_s` holding ref(0) (what the loop does between drive enable and the start of
// an exercise; it lets a PID's integrator take up the weight), then `duration_s` of the
// reference; only the latter is scored.
Figures run(JointController& ctrl, const sim::PlantOptions& opts, const RefFn& ref, double duration_s,
            const Vec3& external_Nm = Vec3::Zero(), sim::PlantState* final_state = nullptr,
            double preroll_s = 0.0) {
  const sim::RobotParams params;
  sim::Plant plant(params, opts);
  const Reference r0 = ref(0.0);
  sim::PlantState x0;
  x0.q_rad = r0.q_rad;
  x0.qd_rad_s = r0.qd_rad_s;
  // Start with the current that holds the leg up, as after the drive-enable sequence.
  const Vec3 G = opts.gravity ? plant.model().gravity(x0.q_rad) : Vec3(Vec3::Zero());
  for (int j = 0; j < 3; ++j) {
    const auto& d = params.drives[static_cast<std::size_t>(j)];
    x0.i_A[j] = G[j] / (d.gear_ratio * d.torque_constant_Nm_A);
  }
  plant.reset(x0, -n_pre_time(preroll_s));
  plant.set_external_torque(external_Nm);
  JointEstimator est;
  est.reset(sense(plant.state(), est));
  JointState s = est.update(sense(plant.state(), est), kDt);
  ctrl.reset(s);

  Figures f;
  const int n = static_cast<int>(std::lround(duration_s / kDt));
  const int n_pre = static_cast<int>(std::lround(preroll_s / kDt));
  const Reference hold{r0.q_rad, Vec3::Zero(), Vec3::Zero()};
  Vec3 sq = Vec3::Zero();
  for (int k = -n_pre; k < n; ++k) {
    const double t = k * kDt;
    if (k > -n_pre) s = est.update(sense(plant.state(), est), kDt);
    const Reference r = k < 0 ? hold : ref(t);
    const Vec3 e = (r.q_rad - plant.state().q_rad) / kDeg;
    if (k >= 0) {
      sq += e.cwiseAbs2();
      f.max_deg = f.max_deg.cwiseMax(e.cwiseAbs());
    }
    const ControlOutput out = ctrl.update(s, r, kDt);
    f.non_finite = f.non_finite || out.non_finite;
    if (k >= 0 && (out.saturated[0] || out.saturated[1] || out.saturated[2])) ++f.saturated_cycles;
    plant.set_voltage(out.voltage_V);
    plant.advance_to(t + kDt);
  }
  f.rms_deg = (sq / n).cwiseSqrt();
  if (final_state != nullptr) *final_state = plant.state();
  return f;
}

// Peak feedforward voltage of a reference: the computed-torque law at zero error, unclamped.
// Above the supply, the motion is infeasible for any controller.
Vec3 peak_feedforward_V(const RefFn& ref, double duration_s) {
  ComputedTorqueConfig cfg;
  cfg.current_loop = false;  // the model's voltage only
  ComputedTorqueController ct(cfg, 1e9, sim::RobotParams{});
  Vec3 peak = Vec3::Zero();
  for (double t = 0.0; t < duration_s; t += kDt) {
    const Reference r = ref(t);
    JointState s;
    s.q_rad = r.q_rad;
    s.qd_rad_s = r.qd_rad_s;
    peak = peak.cwiseMax(ct.update(s, r, kDt).voltage_V.cwiseAbs());
  }
  return peak;
}

// Minimum-jerk blend from 0 to 1 over [0, T]: position, rate, acceleration.
void min_jerk(double t, double T, double& p, double& v, double& a) {
  const double s = std::clamp(t / T, 0.0, 1.0);
  p = s * s * s * (10.0 - 15.0 * s + 6.0 * s * s);
  v = (t <= 0.0 || t >= T) ? 0.0 : 30.0 * s * s * (1.0 - s) * (1.0 - s) / T;
  a = (t <= 0.0 || t >= T) ? 0.0 : 60.0 * s * (1.0 - s) * (1.0 - 2.0 * s) / (T * T);
}

// cpm-knee: hold 0.5 s, flex 60 deg in 2 s (mean 30 deg/s), hold 0.5 s, extend, hold 0.5 s.
RefFn cpm_knee(const Posture& posture) {
  return [posture](double t) {
    const double amp = 60.0 * kDeg, T = 2.0;
    double p = 0, v = 0, a = 0;
    if (t < 3.0) {
      min_jerk(t - 0.5, T, p, v, a);
    } else {
      min_jerk(t - 3.0, T, p, v, a);
      p = 1.0 - p, v = -v, a = -a;
    }
    const Sample3 m = posture.to_model(Sample3{Vec3(0, amp * p, 0), Vec3(0, amp * v, 0), Vec3(0, amp * a, 0)});
    return Reference{m.pos, m.vel, m.acc};
  };
}
constexpr double kCpmDuration_s = 5.5;

// 0.5 Hz gait-like cycle, all joints starting at rest: hip -20..20, knee 0..60, ankle 15..-15.
RefFn gait(const Posture& posture) {
  return [posture](double t) {
    const double w = 2.0 * kPi * 0.5, c = std::cos(w * t), sn = std::sin(w * t);
    const Vec3 amp(-20.0 * kDeg, -30.0 * kDeg, 15.0 * kDeg);
    Sample3 a;
    a.pos = Vec3(amp[0] * c, -amp[1] * (1.0 - c) * 1.0, amp[2] * c);
    a.pos[1] = 30.0 * kDeg * (1.0 - c);
    a.vel = Vec3(-amp[0] * w * sn, 30.0 * kDeg * w * sn, -amp[2] * w * sn);
    a.acc = Vec3(-amp[0] * w * w * c, 30.0 * kDeg * w * w * c, -amp[2] * w * w * c);
    const Sample3 m = posture.to_model(a);
    return Reference{m.pos, m.vel, m.acc};
  };
}
constexpr double kGaitDuration_s = 6.0;  // three cycles

sim::PlantOptions full_plant() { return sim::PlantOptions{}; }
sim::PlantOptions frictionless_plant() {
  sim::PlantOptions o;
  o.friction = false;
  return o;
}

void expect_targets(const Figures& f, double rms_deg, double max_deg, const char* what) {
  EXPECT_FALSE(f.non_finite) << what;
  for (int j = 0; j < 3; ++j) {
    EXPECT_LT(f.rms_deg[j], rms_deg) << what << " joint " << j << ": " << text(f);
    EXPECT_LT(f.max_deg[j], max_deg) << what << " joint " << j << ": " << text(f);
  }
}

void report(const char* what, const Figures& f) {
  std::printf("[figures] %-48s %s\n", what, text(f).c_str());
  ::testing::Test::RecordProperty(what, text(f));
}

TEST(ClosedLoopComputedTorque, FrictionlessPlantTracksGait) {
  ComputedTorqueConfig cfg;
  cfg.friction_compensation = 0.0;  // the plant has none: the model is perfect
  ComputedTorqueController ct(cfg, 24.0, sim::RobotParams{});
  const Figures f = run(ct, frictionless_plant(), gait(Posture::seated()), kGaitDuration_s);
  report("ct frictionless gait seated", f);
  expect_targets(f, 1.0, 3.0, "gait");
}

// Supine, the thigh is horizontal: its weight alone takes 28 N m (22 V of the 24 V) at the
// hip, so the gait cycle (hip to +20 deg at 1.1 rad/s, 6 V of back-EMF) is infeasible there
// for any controller; the gait is run seated (the hanging leg it is meant for).
TEST(ClosedLoopComputedTorque, GaitIsInfeasibleSupineAndFeasibleSeated) {
  const Vec3 supine = peak_feedforward_V(gait(Posture::supine()), kGaitDuration_s);
  const Vec3 seated = peak_feedforward_V(gait(Posture::seated()), kGaitDuration_s);
  const Vec3 cpm = peak_feedforward_V(cpm_knee(Posture::supine()), kCpmDuration_s);
  std::printf("[figures] peak feedforward V: gait supine [%.1f %.1f %.1f], gait seated [%.1f %.1f %.1f], "
              "cpm-knee supine [%.1f %.1f %.1f]\n",
              supine[0], supine[1], supine[2], seated[0], seated[1], seated[2], cpm[0], cpm[1], cpm[2]);
  EXPECT_GT(supine.maxCoeff(), 24.0);
  EXPECT_LT(seated.maxCoeff(), 24.0);
  EXPECT_LT(cpm.maxCoeff(), 24.0);
}

TEST(ClosedLoopComputedTorque, FullPlantMeetsTargets) {
  for (const Posture& posture : {Posture::supine(), Posture::seated()}) {
    ComputedTorqueController ct(ComputedTorqueConfig{}, 24.0, sim::RobotParams{});
    const Figures cpm = run(ct, full_plant(), cpm_knee(posture), kCpmDuration_s);
    report((std::string("ct cpm-knee ") + posture.name()).c_str(), cpm);
    expect_targets(cpm, 0.5, 1.5, "cpm-knee");
  }
  ComputedTorqueController ct(ComputedTorqueConfig{}, 24.0, sim::RobotParams{});
  const Figures g = run(ct, full_plant(), gait(Posture::seated()), kGaitDuration_s);
  report("ct gait seated", g);
  expect_targets(g, 1.0, 3.0, "gait");
}

// The brief asks for the inner current loop to be on or off by which tracks better: both are
// measured here; the default (off) must not be the worse one on the full plant.
TEST(ClosedLoopComputedTorque, CurrentLoopComparison) {
  double rms_sum[2] = {0, 0};
  for (const bool loop : {false, true}) {
    for (const bool ff_l : {false, true}) {
      ComputedTorqueConfig cfg;
      cfg.current_loop = loop;
      cfg.inductance_feedforward = ff_l;
      ComputedTorqueController ct(cfg, 24.0, sim::RobotParams{});
      const Figures g = run(ct, full_plant(), gait(Posture::seated()), kGaitDuration_s);
      const Figures c = run(ct, full_plant(), cpm_knee(Posture::supine()), kCpmDuration_s);
      const std::string tag = std::string(loop ? "current loop" : "no current loop") + (ff_l ? " +L di/dt" : "");
      report(("ct gait seated, " + tag).c_str(), g);
      report(("ct cpm-knee supine, " + tag).c_str(), c);
      expect_targets(g, 1.0, 3.0, tag.c_str());
      if (!ff_l) rms_sum[loop ? 1 : 0] = g.rms_deg.sum() + c.rms_deg.sum();
    }
  }
  const ComputedTorqueConfig defaults;
  EXPECT_LE(rms_sum[defaults.current_loop ? 1 : 0], rms_sum[defaults.current_loop ? 0 : 1]);
}

TEST(ClosedLoopPid, FullPlantFigures) {
  for (const Posture& posture : {Posture::supine(), Posture::seated()}) {
    PidController pid(PidConfig{}, 24.0);
    const Figures cpm = run(pid, full_plant(), cpm_knee(posture), kCpmDuration_s, Vec3::Zero(), nullptr, 2.0);
    report((std::string("pid cpm-knee ") + posture.name()).c_str(), cpm);
    // No model, so looser than computed torque; bounded and stable is the requirement here.
    expect_targets(cpm, 1.0, 3.0, "pid cpm-knee");
  }
  PidController pid(PidConfig{}, 24.0);
  const Figures g = run(pid, full_plant(), gait(Posture::seated()), kGaitDuration_s, Vec3::Zero(), nullptr, 2.0);
  report("pid gait seated", g);
  expect_targets(g, 2.0, 5.0, "pid gait");
}

// Static stiffness at full guidance, measured at the joint: with the reference held, an
// external torque deflects each joint by tau / K (gravity compensated by the model, the
// frictionless plant so that stiction does not hide the deflection).
TEST(ClosedLoopImpedance, FullGuidanceStaticStiffness) {
  ImpedanceConfig cfg;
  cfg.coulomb_compensation = 0.0;  // the plant has no friction to compensate
  cfg.viscous_compensation = 0.0;
  ImpedanceController imp(cfg, 24.0, sim::RobotParams{});
  const Vec3 q_hold = Posture::supine().to_model_rad(Vec3(20 * kDeg, 40 * kDeg, 0.0));
  const Vec3 tau_ext(3.0, -2.0, 0.5);
  sim::PlantState x;
  run(imp, frictionless_plant(), [&](double) { return Reference{q_hold, Vec3::Zero(), Vec3::Zero()}; }, 4.0,
      tau_ext, &x);
  const double delta = 2.0 * kPi / (4096.0 * 19.0);
  for (int j = 0; j < 3; ++j) {
    const double k = cfg.stiffness_Nm_rad[static_cast<std::size_t>(j)];
    // Within one count of quantisation (the controller sees floor(q)), plus settling residue.
    EXPECT_NEAR(x.q_rad[j] - q_hold[j], tau_ext[j] / k, delta + 1e-5) << "joint " << j;
    EXPECT_NEAR(x.qd_rad_s[j], 0.0, 1e-3);
  }
}

// Transparent mode on the full plant: the leg, left at an offset from the reference, stays
// where it is (weight compensated, no pull), and the compensation does not destabilise it.
TEST(ClosedLoopImpedance, ZeroGuidanceHoldsPoseWithoutPull) {
  ImpedanceConfig cfg;
  cfg.guidance_percent = 0.0;
  ImpedanceController imp(cfg, 24.0, sim::RobotParams{});
  const Vec3 q_start = Posture::supine().to_model_rad(Vec3(20 * kDeg, 40 * kDeg, 10 * kDeg));
  const Vec3 q_ref = q_start + Vec3(0.3, 0.3, 0.3);
  sim::PlantState x;
  run(imp, full_plant(),
      [&](double t) { return Reference{t <= 0.0 ? q_start : q_ref, Vec3::Zero(), Vec3::Zero()}; }, 3.0,
      Vec3::Zero(), &x);
  for (int j = 0; j < 3; ++j) {
    EXPECT_NEAR(x.q_rad[j], q_start[j], 0.5 * kDeg) << "joint " << j;
    EXPECT_NEAR(x.qd_rad_s[j], 0.0, 0.01) << "joint " << j;
  }
}

// Transparent mode lets the patient's effort through: a 2 N m push at the knee moves it far
// (vs 2 / K = 1.1 deg at full guidance).
TEST(ClosedLoopImpedance, ZeroGuidanceLetsEffortThrough) {
  ImpedanceConfig cfg;
  cfg.guidance_percent = 0.0;
  ImpedanceController imp(cfg, 24.0, sim::RobotParams{});
  const Vec3 q0 = Posture::supine().to_model_rad(Vec3(20 * kDeg, 40 * kDeg, 10 * kDeg));
  sim::PlantState x;
  run(imp, full_plant(), [&](double) { return Reference{q0, Vec3::Zero(), Vec3::Zero()}; }, 0.5,
      Vec3(0.0, 2.0, 0.0), &x);
  EXPECT_GT(x.q_rad[1] - q0[1], 5.0 * kDeg);
  std::printf("[figures] impedance 0 %%: knee moved %.1f deg in 0.5 s under 2 N m\n", (x.q_rad[1] - q0[1]) / kDeg);
}

}  // namespace
}  // namespace llrr::firmware
