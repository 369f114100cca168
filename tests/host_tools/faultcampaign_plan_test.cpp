// The campaign's draws and its judge. The draws are checked by the firmware's own parsers (a
// drawn spec the firmware would refuse is a wasted session) and against the space's bounds;
// the judge is given summaries with one broken invariant each and must name it.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <set>

#include "firmware/app/injection.h"
#include "firmware/plant_backend/plant_backend.h"
#include "host_tools/faultcampaign/campaign_plan.h"
#include "host_tools/faultcampaign/session_check.h"

namespace llrr::tools::faultcampaign {
namespace {

using nlohmann::json;

CampaignSpace test_space() {
  CampaignSpace s;
  s.firmware = "/bin/llrr-firmware";
  s.board = "boards/sim/board.yaml";
  s.exercises = {"cpm-knee", "cpm-ankle"};
  s.controllers = {"pid", "computed-torque", "impedance"};
  s.worlds = {"w1.yaml", "w2.yaml"};
  s.patients = {"", "p.yaml"};
  s.joint_sensors = true;
  s.start_centre_deg = {-90.0, 0.0, 90.0};
  s.start_min_deg = {-100.0, -3.0, 80.0};  // the knee's centre sits near its bound
  s.start_max_deg = {-80.0, 20.0, 100.0};
  return s;
}

std::string arg_after(const std::vector<std::string>& argv, const std::string& flag) {
  for (std::size_t i = 0; i + 1 < argv.size(); ++i) {
    if (argv[i] == flag) return argv[i + 1];
  }
  return {};
}

TEST(FaultCampaignPlan, TheSameSeedDrawsTheSameSessionAndSeedsDiffer) {
  const CampaignSpace s = test_space();
  EXPECT_EQ(draw_session(s, 42).argv, draw_session(s, 42).argv);
  std::set<std::vector<std::string>> distinct;
  for (std::uint64_t i = 0; i < 50; ++i) distinct.insert(draw_session(s, session_seed(1, i)).argv);
  EXPECT_EQ(distinct.size(), 50u);
  EXPECT_NE(session_seed(1, 0), session_seed(2, 0));
  EXPECT_NE(session_seed(1, 0), session_seed(1, 1));
}

TEST(FaultCampaignPlan, EveryDrawIsInsideTheSpaceAndTheFirmwareParsesIt) {
  const CampaignSpace s = test_space();
  std::set<std::string> kinds;
  std::size_t with_patient = 0, fault_counts[3] = {0, 0, 0};
  for (std::uint64_t i = 0; i < 2000; ++i) {
    const SessionPlan p = draw_session(s, session_seed(9, i));
    ASSERT_GE(p.duration_s, s.duration_min_s);
    ASSERT_LE(p.duration_s, s.duration_max_s);
    const std::array<double, 3> q = firmware::parse_start_q_deg(arg_after(p.argv, "--start-q-deg"));
    for (std::size_t j = 0; j < 3; ++j) {
      EXPECT_GE(q[j], s.start_min_deg[j] - 0.05) << j;
      EXPECT_LE(q[j], s.start_max_deg[j] + 0.05) << j;
      EXPECT_LE(std::abs(q[j] - s.start_centre_deg[j]), s.start_range_deg + 0.05) << j;
    }
    ASSERT_LE(p.faults.size(), 2u);
    ++fault_counts[p.faults.size()];
    for (const DrawnFault& f : p.faults) {
      const firmware::Injection parsed = firmware::parse_injection(f.spec);  // throws if the firmware would refuse it
      EXPECT_EQ(std::string(firmware::injection_kind_name(parsed.kind)), fault_kind_name(f.kind)) << f.spec;
      EXPECT_EQ(parsed.joint, f.joint) << f.spec;
      EXPECT_NEAR(parsed.t_s, f.t_s, 1e-9) << f.spec;
      EXPECT_GE(f.t_s, 0.5);
      EXPECT_LE(f.t_s, p.duration_s);
      kinds.insert(f.spec.substr(0, f.spec.find_first_of(":@")));
    }
    for (const PatientStep& st : p.patient_steps) {
      const firmware::PatientTorque parsed = firmware::parse_patient_torque(st.spec);
      EXPECT_NEAR(parsed.torque_Nm, st.torque_Nm, 1e-9);
      EXPECT_LE(std::abs(st.torque_Nm), s.patient_torque_max_Nm);
      ++with_patient;
    }
    if (p.controller == "impedance") {
      EXPECT_FALSE(arg_after(p.argv, "--guidance").empty());
    } else {
      EXPECT_TRUE(arg_after(p.argv, "--guidance").empty());
    }
  }
  EXPECT_EQ(kinds.size(), kFaultKindCount);  // every kind is drawn (joint sensors on)
  EXPECT_GT(fault_counts[0], 400u);
  EXPECT_GT(fault_counts[2], 400u);
  EXPECT_GT(with_patient, 800u);
  EXPECT_LT(with_patient, 1200u);
}

TEST(FaultCampaignPlan, WithoutJointSensorsNoJointSensorFaultIsDrawn) {
  CampaignSpace s = test_space();
  s.joint_sensors = false;
  for (std::uint64_t i = 0; i < 500; ++i) {
    for (const DrawnFault& f : draw_session(s, i).faults) EXPECT_EQ(f.spec.find("joint-sensor"), std::string::npos);
  }
}

TEST(FaultCampaignPlan, TheReproducingCommandQuotesWhatTheShellWouldSplit) {
  EXPECT_EQ(shell_command({"/b/llrr-firmware", "--board", "my board.yaml", "--inject", "estop@1.000"}, "/o"),
            "/b/llrr-firmware --board 'my board.yaml' --inject estop@1.000 --out /o");
  EXPECT_EQ(shell_command({"a", "it's"}, "d"), "a 'it'\\''s' --out d");
}

// --- the judge ---

SessionPlan plan_with(const std::string& spec, FaultKind kind, double t_s, int count = 0) {
  SessionPlan p;
  DrawnFault f;
  f.kind = kind;
  f.spec = spec;
  f.t_s = t_s;
  f.count = count;
  p.faults.push_back(f);
  return p;
}

json healthy_summary(const std::string& end) {
  return {{"end", end},
          {"reason", ""},
          {"faults", json::array()},
          {"injections", json::array()},
          {"truth",
           {{"min_margin_to_hard_limit_deg", {3.0, 4.0, 5.0}},
            {"end_stop_peak_torque_Nm", {0.0, 0.0, 0.0}},
            {"standstill", {{"reached", true}, {"at_s", 1.0}}},
            {"moved_after_power_off_deg", {0.5, nullptr, 0.2}}}}};
}

ProcessEnd exited(int code) {
  ProcessEnd e;
  e.exit_code = code;
  return e;
}

TEST(FaultCampaignCheck, AHealthySessionKeepsEveryInvariant) {
  const SessionVerdict v = check_session({}, exited(0), healthy_summary("completed").dump(), {});
  EXPECT_TRUE(v.violations.empty());
  EXPECT_EQ(v.outcome, "completed");
  EXPECT_DOUBLE_EQ(*v.min_margin_deg, 3.0);
  EXPECT_DOUBLE_EQ(*v.max_moved_after_off_deg, 0.5);
  EXPECT_TRUE(*v.standstill);
}

TEST(FaultCampaignCheck, AJointPastItsHardLimitOrOnItsEndStopIsAViolation) {
  json s = healthy_summary("completed");
  s["truth"]["min_margin_to_hard_limit_deg"] = {3.0, -0.25, 5.0};
  SessionVerdict v = check_session({}, exited(0), s.dump(), {});
  ASSERT_EQ(v.violations.size(), 1u);
  EXPECT_NE(v.violations[0].find("knee went 0.25 deg past a hard limit"), std::string::npos) << v.violations[0];
  s = healthy_summary("completed");
  s["truth"]["end_stop_peak_torque_Nm"] = {0.0, 0.0, 12.5};
  v = check_session({}, exited(0), s.dump(), {});
  ASSERT_EQ(v.violations.size(), 1u);
  EXPECT_NE(v.violations[0].find("ankle hit its end stop"), std::string::npos) << v.violations[0];
}

TEST(FaultCampaignCheck, TheExitCodeMustMatchTheRecordedOutcome) {
  json s = healthy_summary("completed");
  s["faults"] = json::array({{{"name", "soft-limit"}, {"t_s", 1.0}}});
  EXPECT_EQ(check_session({}, exited(0), s.dump(), {}).violations.size(), 1u);   // exit 0 with a fault
  EXPECT_EQ(check_session({}, exited(2), healthy_summary("fault").dump(), {}).violations.size(), 1u);  // no fault
  EXPECT_EQ(check_session({}, exited(2), healthy_summary("completed").dump(), {}).violations.size(), 2u);
  EXPECT_EQ(check_session({}, exited(3), healthy_summary("error").dump(), {}).violations.size(), 1u);
  EXPECT_EQ(check_session({}, exited(9), "", {}).outcome, "error");
  EXPECT_FALSE(check_session({}, exited(9), "", {}).violations.empty());
  EXPECT_TRUE(check_session({}, exited(1), "", {}).violations.empty());  // refused before the output folder
  EXPECT_FALSE(check_session({}, exited(0), "", {}).violations.empty());  // completed without a record
  json no_truth = healthy_summary("completed");
  no_truth.erase("truth");
  EXPECT_FALSE(check_session({}, exited(0), no_truth.dump(), {}).violations.empty());
}

TEST(FaultCampaignCheck, CrashesAndHangsAreViolations) {
  ProcessEnd crash;
  crash.signal = 11;
  EXPECT_EQ(check_session({}, crash, "", {}).outcome, "crash");
  EXPECT_FALSE(check_session({}, crash, "", {}).violations.empty());
  ProcessEnd hang;
  hang.timed_out = true;
  EXPECT_EQ(check_session({}, hang, "", {}).outcome, "hang");
  EXPECT_FALSE(check_session({}, hang, "", {}).violations.empty());
}

TEST(FaultCampaignCheck, DetectionIsJudgedAgainstTheDocumentedBound) {
  const LatencyContext c;  // 1 kHz
  const SessionPlan p = plan_with("encoder-jump:knee@1.000", FaultKind::kEncoderJump, 1.0);
  auto summary_with = [](const json& t_detect, double t_fault) {
    json s = healthy_summary("fault");
    s["faults"] = json::array({{{"name", "encoder-jump"}, {"t_s", t_fault}}});
    s["injections"] = json::array({{{"spec", "encoder-jump:knee@1.000"}, {"t_inject_s", 1.0}, {"t_detect_s", t_detect}}});
    return s.dump();
  };
  SessionVerdict v = check_session(p, exited(2), summary_with(1.001, 1.001), c);
  EXPECT_TRUE(v.violations.empty());
  EXPECT_NEAR(*v.faults[0].latency_s, 0.001, 1e-12);
  v = check_session(p, exited(2), summary_with(1.010, 1.010), c);
  ASSERT_EQ(v.violations.size(), 1u);
  EXPECT_NE(v.violations[0].find("detected after 10 ms (bound 2 ms)"), std::string::npos) << v.violations[0];
  v = check_session(p, exited(2), summary_with(nullptr, 1.5), c);
  ASSERT_EQ(v.violations.size(), 1u);
  EXPECT_NE(v.violations[0].find("never detected"), std::string::npos);
  // Injected after another fault had ended the session: nothing to detect.
  v = check_session(p, exited(2), summary_with(nullptr, 0.7), c);
  EXPECT_TRUE(v.violations.empty());
  EXPECT_FALSE(v.faults[0].applied);
}

TEST(FaultCampaignCheck, FaultsSeenOnlyThroughMotionHaveNoTimeBound) {
  const LatencyContext c;
  EXPECT_FALSE(latency_bound_s(plan_with("x", FaultKind::kEncoderFreeze, 1.0).faults[0], c));
  EXPECT_FALSE(latency_bound_s(plan_with("x", FaultKind::kJointSensorStuck, 1.0).faults[0], c));
  EXPECT_FALSE(latency_bound_s(plan_with("x", FaultKind::kJointSensorNoise, 1.0).faults[0], c));
  EXPECT_NEAR(*latency_bound_s(plan_with("x", FaultKind::kStall, 1.0, 40).faults[0], c), 0.042, 1e-12);
  EXPECT_NEAR(*latency_bound_s(plan_with("x", FaultKind::kOverruns, 1.0, 8).faults[0], c), 5 * 1.5e-3 + 2e-3, 1e-12);
  EXPECT_NEAR(*latency_bound_s(plan_with("x", FaultKind::kJointSensorJump, 1.0).faults[0], c), 0.007, 1e-12);
  // A frozen encoder that is never detected is judged by the margins alone.
  const SessionPlan p = plan_with("encoder-freeze:hip@1.000", FaultKind::kEncoderFreeze, 1.0);
  json s = healthy_summary("completed");
  s["injections"] = json::array({{{"spec", "encoder-freeze:hip@1.000"}, {"t_inject_s", 1.0}, {"t_detect_s", nullptr}}});
  EXPECT_TRUE(check_session(p, exited(0), s.dump(), c).violations.empty());
  s["truth"]["min_margin_to_hard_limit_deg"] = {-30.0, 4.0, 5.0};
  EXPECT_EQ(check_session(p, exited(0), s.dump(), c).violations.size(), 1u);
}

}  // namespace
}  // namespace llrr::tools::faultcampaign
