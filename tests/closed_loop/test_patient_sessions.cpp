// The patient profile in a session: its limits refuse what does not fit before anything is
// enabled, a commissioning board takes none, and summary.json records the profile used.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "firmware/app/session.h"
#include "tests/closed_loop/session_files.h"

namespace llrr::firmware {
namespace {

const std::string kSrc = LLRR_SOURCE_DIR;
const std::string kBoard = kSrc + "/boards/sim/board.yaml";

std::string out_dir(const std::string& name) { return test::fresh_out_dir("llrr_patient_session_", name); }
using test::summary_of;

// The sim board with a patient attached (it ships as commissioning: its plant has no leg).
SessionOptions with_patient(const std::string& exercise, const std::string& patient) {
  SessionOptions o;
  o.board_path = kBoard;
  o.exercise = exercise;
  o.patient_path = patient;
  o.plots = false;
  o.edit_board = [](BoardConfig& b) { b.commissioning = false; };
  return o;
}

TEST(PatientSession, TheReferencePatientIsTheDefaultAndSummaryRecordsIt) {
  SessionOptions o = with_patient("cpm-knee", "");
  o.out_dir = out_dir("reference");
  const SessionResult r = run_session(o);
  ASSERT_EQ(r.end, SessionEnd::kCompleted) << r.reason;
  ASSERT_TRUE(r.patient.has_value());
  EXPECT_EQ(r.patient->name, "reference");
  const nlohmann::json s = summary_of(o.out_dir);
  EXPECT_EQ(s["patient"]["path"], kReferencePatientFile);
  EXPECT_EQ(s["patient"]["height_m"], 1.75);
  EXPECT_EQ(s["patient"]["sex"], "male");
  EXPECT_EQ(s["patient"]["rom_deg"]["knee"]["max"], 120.0);
  EXPECT_EQ(s["patient"]["velocity_max_deg_s"]["ankle"], 250.0);
  EXPECT_EQ(s["referencing"]["method"], "joint-sensor");
  EXPECT_EQ(s["referencing"]["ok"], true);
  EXPECT_EQ(s["start_step_deg"].size(), 3u);
}

TEST(PatientSession, AnExerciseBeyondTheProfilesRangeIsRefusedBeforeAnythingMoves) {
  SessionOptions o = with_patient("cpm-knee", kSrc + "/boards/patients/narrow-knee.yaml");
  o.out_dir = out_dir("narrow");
  const SessionResult r = run_session(o);
  EXPECT_EQ(r.end, SessionEnd::kRefused) << r.reason;
  EXPECT_EQ(r.exit_code(), 1);
  EXPECT_EQ(r.cycles, 0u);
  EXPECT_NE(r.reason.find("knee"), std::string::npos) << r.reason;
  EXPECT_EQ(summary_of(o.out_dir)["patient"]["name"], "narrow-knee");
}

TEST(PatientSession, ARangeOutsideTheHardLimitsIsRefusedNamingJointAndValue) {
  const auto file = std::filesystem::path(::testing::TempDir()) / "llrr_patient_wide_hip.yaml";
  std::ofstream(file) << "name: wide\nheight_m: 1.7\nmass_kg: 70\nsex: male\nside: right\n"
                         "hip:   {rom_deg: {min: -10, max: 120}, velocity_max_deg_s: 100}\n"
                         "knee:  {rom_deg: {min: 0, max: 100}, velocity_max_deg_s: 100}\n"
                         "ankle: {rom_deg: {min: -20, max: 15}, velocity_max_deg_s: 100}\n";
  const SessionResult r = run_session(with_patient("cpm-knee", file.string()));
  EXPECT_EQ(r.end, SessionEnd::kRefused);
  EXPECT_EQ(r.cycles, 0u);
  EXPECT_NE(r.reason.find("hip.rom_deg.max = 120 deg"), std::string::npos) << r.reason;
  EXPECT_NE(r.reason.find("hard limits [-105, 5] deg"), std::string::npos) << r.reason;
}

TEST(PatientSession, ABadProfileIsRefusedWithItsFileLineAndKey) {
  const auto file = std::filesystem::path(::testing::TempDir()) / "llrr_patient_bad_mass.yaml";
  std::ofstream(file) << "height_m: 1.7\nmass_kg: 700\n";
  const SessionResult r = run_session(with_patient("cpm-knee", file.string()));
  EXPECT_EQ(r.end, SessionEnd::kRefused);
  EXPECT_NE(r.reason.find(file.string() + ":2:10: mass_kg = 700"), std::string::npos) << r.reason;
}

TEST(PatientSession, ACommissioningBoardTakesNoPatient) {
  SessionOptions o;
  o.board_path = kSrc + "/boards/sim/supine.yaml";  // the robot alone, lying
  o.exercise = "cpm-knee";
  o.duration_s = 2.0;
  o.patient_path = kSrc + "/boards/patients/reference.yaml";
  const SessionResult r = run_session(o);
  EXPECT_EQ(r.end, SessionEnd::kRefused);
  EXPECT_NE(r.reason.find("commissioning"), std::string::npos) << r.reason;
  o.patient_path.clear();
  // Without a patient it gets as far as the drives' check, which refuses lying at the hip
  // (test_feasibility): the robot alone was the model, no patient in it.
  const SessionResult plain = run_session(o);
  EXPECT_EQ(plain.end, SessionEnd::kRefused) << plain.reason;
  EXPECT_NE(plain.reason.find("above its torque cap"), std::string::npos) << plain.reason;
  EXPECT_FALSE(plain.patient.has_value());
}

}  // namespace
}  // namespace llrr::firmware
