// The cycle's real-time rules, proven on full sessions against the plant backend:
// it never allocates, and telemetry never blocks it.
#include <gtest/gtest.h>

#include "firmware/app/session.h"
#include "tests/support/allocation_counter.h"

namespace llrr::firmware {
namespace {

const std::string kBoard = std::string(LLRR_SOURCE_DIR) + "/boards/sim/board.yaml";

// Arms the counter for the whole of every cycle from `from` on: read, estimate, control,
// supervise, write, overrun check, statistics, telemetry push.
class ArmingHook final : public CycleHook {
 public:
  explicit ArmingHook(std::uint64_t from) : from_(from) {}
  void before_cycle(std::uint64_t index, double) noexcept override {
    if (index >= from_) llrr::test::arm_allocation_counter(true);
    ++cycles_;
  }
  void after_cycle(std::uint64_t) noexcept override {}
  void cycle_done(std::uint64_t) noexcept override { llrr::test::arm_allocation_counter(false); }
  std::uint64_t cycles_ = 0;

 private:
  std::uint64_t from_;
};

TEST(CounterSelfTest, CountsAnAllocationOfTheArmedThread) {
  const std::uint64_t before = llrr::test::allocation_count();
  llrr::test::arm_allocation_counter(true);
  // A direct call of the allocation function, which unlike a new-expression may not be elided.
  void* volatile p = ::operator new(16);
  llrr::test::arm_allocation_counter(false);
  ::operator delete(p);
  EXPECT_EQ(llrr::test::allocation_count() - before, 1u);
}

void expect_no_allocation(const std::string& board, const std::string& exercise, const std::string& controller,
                          const std::vector<std::string>& injections = {}) {
  ArmingHook hook(5);  // the first cycles may touch lazily initialised library state
  SessionOptions o;
  o.board_path = board;
  o.exercise = exercise;
  o.controller = controller;
  o.test_hook = &hook;
  o.out_dir = ::testing::TempDir() + "llrr_noalloc_" + exercise + "_" + controller;  // CSV writer active too
  o.plots = false;
  for (const auto& s : injections) o.injections.push_back(parse_injection(s));
  const std::uint64_t before = llrr::test::allocation_count();
  const SessionResult r = run_session(o);
  llrr::test::arm_allocation_counter(false);
  EXPECT_GT(hook.cycles_, 1000u);
  EXPECT_EQ(llrr::test::allocation_count() - before, 0u) << "operator new called inside the cycle (" << exercise << ", " << controller
                                      << ")";
  EXPECT_GT(r.tracking_samples, 0u) << r.reason;
}

TEST(RealtimeRules, CycleNeverAllocatesWithComputedTorque) { expect_no_allocation(kBoard, "cpm-knee", "computed-torque"); }
TEST(RealtimeRules, CycleNeverAllocatesWithPid) { expect_no_allocation(kBoard, "gait", "pid"); }
TEST(RealtimeRules, CycleNeverAllocatesWithImpedance) { expect_no_allocation(kBoard, "cpm-knee", "impedance"); }
TEST(RealtimeRules, CycleNeverAllocatesThroughAFaultAndItsStop) {
  expect_no_allocation(kBoard, "cpm-knee", "computed-torque", {"drive-fault:knee@2", "overruns:2@1"});
}

TEST(RealtimeRules, StalledTelemetryDropsAndCountsButNeverBlocksTheLoop) {
  SessionOptions o;
  o.board_path = kBoard;
  o.exercise = "cpm-knee";
  const SessionResult normal = run_session(o);
  ASSERT_EQ(normal.end, SessionEnd::kCompleted) << normal.reason;
  ASSERT_EQ(normal.telemetry_dropped, 0u);

  o.edit_board = [](BoardConfig& b) { b.telemetry_ring_capacity = 16; };
  o.stall_telemetry_consumer = true;
  const SessionResult stalled = run_session(o);
  ASSERT_EQ(stalled.end, SessionEnd::kTelemetryLost) << stalled.reason;  // completed, records lost: exit 5
  EXPECT_EQ(stalled.telemetry_ring_capacity, 16u);
  // The loop ran exactly as without the stall (same cycles, no overrun), the ring kept the
  // first 16 records and every other one was dropped and counted.
  EXPECT_EQ(stalled.cycles, normal.cycles);
  EXPECT_EQ(stalled.overruns, 0u);
  EXPECT_EQ(stalled.telemetry_written, 16u);
  EXPECT_EQ(stalled.telemetry_dropped, stalled.cycles - 16u);
  ASSERT_EQ(stalled.telemetry.size(), 16u);
  EXPECT_DOUBLE_EQ(stalled.telemetry.front().t_s, 0.0);
  EXPECT_DOUBLE_EQ(stalled.rms_error_deg[1], normal.rms_error_deg[1]);  // stats never depend on telemetry
}

}  // namespace
}  // namespace llrr::firmware
