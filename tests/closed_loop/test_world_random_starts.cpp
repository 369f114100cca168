// Twenty seeded random start poses inside the patient's range of motion, in the nominal world,
// with the drives' incremental counters at arbitrary power-up values: every cpm-knee and gait
// session references the joints to their joint sensors, starts without a jump (the largest
// reference step of the first second below 0.1 deg on every joint), completes, and never
// touches an end stop (summary's truth: peak contact torque 0 on every joint).
//
// Where in the range: the reference patient's range of motion (the tightened soft limits, 3
// deg off their edges), within what the drives can hold that leg at in the standing posture:
// hip flexion <= 10 deg and knee flexion <= 60 deg. Beyond, the session does not start:
// with the hip flexed 25 deg and the knee straight, holding the leg needs 26.7 V on the hip
// (22.8 V allowed), which the feasibility check refuses before anything moves
// (APoseTheHipCannotHoldIsRefusedBeforeAnythingMoves); with the knee flexed 70 deg and the
// hip at neutral the hold passes the feasibility check but the knee's current passes its
// 15 A limit within 11 ms of the enable (an over-current fault: firmware/control/README.md,
// "In the worlds", open points).
//
// Run time: cpm-knee runs in full (its soft start from the drawn pose, 0 -> 60 -> 0 deg, soft
// stop); gait (at the amplitude the worlds use, world_support.h) is cut to 3 s with
// --duration: the soft start from the drawn pose and the first part of the first stride, then
// the soft stop, which is what the start and the referencing depend on; the full gait runs in
// every world in test_world_mismatch.cpp.
#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <random>
#include <string>

#include "firmware/config/patient_profile.h"
#include "firmware/exercise/posture.h"
#include "tests/closed_loop/world_support.h"

namespace llrr::firmware::world_test {
namespace {

constexpr int kPoses = 20;
constexpr double kMargin_deg = 3.0;  // inside the tightened soft limits, off their edges
// What the drives can hold the reference patient's leg at (anatomical deg, see above).
constexpr double kHipFlexionHoldMax_deg = 10.0;
constexpr double kKneeFlexionHoldMax_deg = 60.0;

struct Start {
  std::array<double, 3> q_deg{};
  std::array<std::int32_t, 3> counts{};
};

// The soft limits the session will use: the board's, tightened to the reference patient's
// range of motion (the default profile), computed the way the session does.
SafetyLimits patient_limits() {
  BoardConfig b = load_board_config(kBoard);
  b.commissioning = false;
  const PatientProfile p = reference_patient_profile();
  EXPECT_FALSE(apply_patient_limits(p, b).has_value());
  return b.limits;
}

// The model-angle interval of each joint the poses are drawn from: the patient's range (soft
// limits) off its edges, cut to the holdable flexions (mapped through the board's posture).
std::array<std::pair<double, double>, 3> draw_ranges_deg() {
  const SafetyLimits l = patient_limits();
  const auto posture = Posture::from_name(load_board_config(kBoard).posture);
  EXPECT_TRUE(posture.has_value());
  const sim::Vec3 hold = posture->to_model_rad(sim::Vec3(kHipFlexionHoldMax_deg / kDeg, kKneeFlexionHoldMax_deg / kDeg, 0.0));
  const sim::Vec3 zero = posture->to_model_rad(sim::Vec3::Zero());
  std::array<std::pair<double, double>, 3> r{};
  for (std::size_t j = 0; j < 3; ++j) {
    r[j] = {l.joints[j].soft_min_rad * kDeg + kMargin_deg, l.joints[j].soft_max_rad * kDeg - kMargin_deg};
    if (j == 2) continue;  // the ankle: its whole range
    // The flexion bound lies on the side of the neutral the flexion moves towards.
    const auto ji = static_cast<Eigen::Index>(j);
    const double bound = hold[ji] * kDeg;
    if (hold[ji] > zero[ji]) {
      r[j].second = std::min(r[j].second, bound);
    } else {
      r[j].first = std::max(r[j].first, bound);
    }
  }
  return r;
}

std::vector<Start> draw_starts() {
  const auto range = draw_ranges_deg();
  std::mt19937_64 g(20261215);
  std::vector<Start> out(kPoses);
  for (Start& s : out) {
    for (std::size_t j = 0; j < 3; ++j) {
      s.q_deg[j] = uniform(g, range[j].first, range[j].second);
      // Any value a 32-bit drive counter can hold at power-up, wrap-around included.
      s.counts[j] = static_cast<std::int32_t>(static_cast<std::uint32_t>(g() >> 32));
    }
  }
  return out;
}

void expect_clean_start(const Start& s, const std::string& exercise, double duration_s, int k) {
  const std::string world =
      derived_world("nominal", "start" + std::to_string(k),
                    {{"encoders:", "encoders: {start_counts: [" + std::to_string(s.counts[0]) + ", " +
                                       std::to_string(s.counts[1]) + ", " + std::to_string(s.counts[2]) + "]}"}});
  SessionOptions o = world_options(world, exercise, duration_s);
  o.keep_telemetry = false;
  o.start_q_deg = s.q_deg;
  const SessionResult r = run_session(o);
  const std::string what = exercise + " from (" + std::to_string(s.q_deg[0]) + ", " + std::to_string(s.q_deg[1]) +
                           ", " + std::to_string(s.q_deg[2]) + ") deg, counts (" + std::to_string(s.counts[0]) + ", " +
                           std::to_string(s.counts[1]) + ", " + std::to_string(s.counts[2]) + ")";
  std::printf("%s: %s, start step %.4f / %.4f / %.4f deg\n", what.c_str(), session_end_name(r.end),
              r.start_step_deg[0], r.start_step_deg[1], r.start_step_deg[2]);
  ASSERT_EQ(r.end, SessionEnd::kCompleted) << what << ": " << r.reason;
  EXPECT_TRUE(r.faults.empty()) << what;
  ASSERT_TRUE(r.referencing.has_value()) << what;
  EXPECT_TRUE(r.referencing->ok) << what;
  EXPECT_EQ(r.referencing->method, "joint-sensor") << what;
  ASSERT_TRUE(r.truth.has_value()) << what;
  for (std::size_t j = 0; j < 3; ++j) {
    EXPECT_LT(r.start_step_deg[j], 0.1) << what << " " << hal::kJointNames[j];
    EXPECT_EQ(r.truth->end_stop_peak_torque_Nm[j], 0.0) << what << " " << hal::kJointNames[j];
  }
  // The limb really started at the drawn pose: its true range since power-up includes it.
  for (std::size_t j = 0; j < 3; ++j) {
    EXPECT_LE(r.truth->min_q_deg[j], s.q_deg[j] + 1e-6) << what;
    EXPECT_GE(r.truth->max_q_deg[j], s.q_deg[j] - 1e-6) << what;
  }
}

TEST(WorldRandomStarts, CpmKneeFromTwentyPosesReferencesStartsWithoutAJumpAndCompletes) {
  const std::vector<Start> starts = draw_starts();
  for (int k = 0; k < kPoses; ++k) expect_clean_start(starts[static_cast<std::size_t>(k)], "cpm-knee", 0.0, k);
}

TEST(WorldRandomStarts, GaitFromTwentyPosesReferencesStartsWithoutAJumpAndCompletes) {
  const std::vector<Start> starts = draw_starts();
  const std::string gait = gait_at_amplitude(kGaitAmplitudeInWorld);
  for (int k = 0; k < kPoses; ++k) expect_clean_start(starts[static_cast<std::size_t>(k)], gait, 3.0, k);
}

// Outside what the drives can hold, nothing moves: the session is refused before any enable.
TEST(WorldRandomStarts, APoseTheHipCannotHoldIsRefusedBeforeAnythingMoves) {
  Start s;
  s.q_deg = {-65.0, 0.0, 90.0};  // hip flexed 25 deg, knee straight, foot at a right angle
  s.counts = {123456, -654321, 42};
  const std::string world = derived_world("nominal", "start_unholdable", {{"encoders:", "encoders: {start_counts: [123456, -654321, 42]}"}});
  SessionOptions o = world_options(world, "cpm-knee");
  o.start_q_deg = s.q_deg;
  const SessionResult r = run_session(o);
  EXPECT_EQ(r.end, SessionEnd::kRefused);
  EXPECT_EQ(r.cycles, 0u);
  EXPECT_NE(r.reason.find("beyond the hip drive"), std::string::npos) << r.reason;
  ASSERT_TRUE(r.referencing.has_value()) << "refused after referencing, from the measured pose";
  EXPECT_TRUE(r.referencing->ok);
}

// The draws really are spread over the range and the counters over the 32-bit span: a test
// of twenty poses that all fell near the neutral would prove little.
TEST(WorldRandomStarts, TheDrawsCoverTheRangeOfMotion) {
  const auto range = draw_ranges_deg();
  const std::vector<Start> starts = draw_starts();
  for (std::size_t j = 0; j < 3; ++j) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    bool negative = false, positive = false;
    for (const Start& s : starts) {
      lo = std::min(lo, s.q_deg[j]);
      hi = std::max(hi, s.q_deg[j]);
      negative = negative || s.counts[j] < 0;
      positive = positive || s.counts[j] > 0;
    }
    const double span = range[j].second - range[j].first;
    EXPECT_GT(span, 10.0) << hal::kJointNames[j];
    EXPECT_GT(hi - lo, 0.6 * span) << hal::kJointNames[j];
    EXPECT_TRUE(negative && positive) << hal::kJointNames[j];
  }
}

}  // namespace
}  // namespace llrr::firmware::world_test
