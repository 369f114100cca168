// The cycle's real-time rules, proven on full sessions against the plant backend:
// it never allocates, and telemetry never blocks it.
#include <gtest/gtest.h>

#include <filesystem>

#include <cstdlib>
#include <new>

#include "firmware/app/session.h"
#include "tests/closed_loop/joint_sensor_world.h"
#include "tests/support/allocation_counter.h"
#include "tests/support/real_clock_board.h"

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

// Every C allocation function, called through volatile pointers so no call can be elided or
// folded into another; each counts once, and only on an armed thread.
TEST(CounterSelfTest, CountsEveryCAllocationFunction) {
  void* (*volatile c_malloc)(std::size_t) = &std::malloc;
  void* (*volatile c_calloc)(std::size_t, std::size_t) = &std::calloc;
  void* (*volatile c_realloc)(void*, std::size_t) = &std::realloc;
  void* (*volatile c_aligned_alloc)(std::size_t, std::size_t) = &std::aligned_alloc;
  int (*volatile c_posix_memalign)(void**, std::size_t, std::size_t) = &posix_memalign;
  const std::uint64_t before = llrr::test::allocation_count();
  llrr::test::arm_allocation_counter(true);
  void* a = c_malloc(24);
  void* b = c_calloc(4, 8);
  void* c = c_realloc(a, 4096);
  void* d = c_aligned_alloc(64, 128);
  void* e = nullptr;
  const int rc = c_posix_memalign(&e, 64, 128);
  llrr::test::arm_allocation_counter(false);
  void* f = c_malloc(24);  // disarmed: not counted
  EXPECT_EQ(llrr::test::allocation_count() - before, 5u);
  EXPECT_EQ(rc, 0);
  for (void* p : {b, c, d, e, f}) {
    EXPECT_NE(p, nullptr);
    std::free(p);
  }
}

TEST(CounterSelfTest, CountsAlignedAndArrayNew) {
  struct alignas(64) Wide {
    char bytes[64];
  };
  const std::uint64_t before = llrr::test::allocation_count();
  llrr::test::arm_allocation_counter(true);
  void* volatile p = ::operator new(sizeof(Wide), std::align_val_t{alignof(Wide)});
  void* volatile q = ::operator new[](32);
  llrr::test::arm_allocation_counter(false);
  ::operator delete(p, std::align_val_t{alignof(Wide)});
  ::operator delete[](q);
  EXPECT_EQ(llrr::test::allocation_count() - before, 2u);
}

SessionResult expect_no_allocation(const std::string& board, const std::string& exercise, const std::string& controller,
                                   const std::vector<std::string>& injections = {}, SessionOptions o = {}) {
  ArmingHook hook(5);  // the first cycles may touch lazily initialised library state
  o.board_path = board;
  o.exercise = exercise;
  o.controller = controller;
  o.test_hook = &hook;
  o.out_dir = ::testing::TempDir() + "llrr_noalloc_" + std::filesystem::path(exercise).stem().string() + "_" + controller;  // CSV writer active too
  o.plots = false;
  for (const auto& s : injections) o.injections.push_back(parse_injection(s));
  const std::uint64_t before = llrr::test::allocation_count();
  const SessionResult r = run_session(o);
  llrr::test::arm_allocation_counter(false);
  EXPECT_GT(hook.cycles_, 1000u);
  EXPECT_EQ(llrr::test::allocation_count() - before, 0u) << "heap allocation inside the cycle (" << exercise << ", " << controller
                                      << ")";
  EXPECT_GT(r.tracking_samples, 0u) << r.reason;
  return r;
}

TEST(RealtimeRules, CycleNeverAllocatesWithComputedTorque) { expect_no_allocation(kBoard, "cpm-knee", "computed-torque"); }
// The gait the drives carry with the patient's leg (PID ends it in an over-current fault at
// 3.3 s: thousands of cycles, a fault and its stop included).
TEST(RealtimeRules, CycleNeverAllocatesWithPid) {
  expect_no_allocation(kBoard, std::string(LLRR_SOURCE_DIR) + "/boards/sim/exercises/gait-70.yaml", "pid");
}
TEST(RealtimeRules, CycleNeverAllocatesWithImpedance) { expect_no_allocation(kBoard, "cpm-knee", "impedance"); }
TEST(RealtimeRules, CycleNeverAllocatesThroughAFaultAndItsStop) {
  expect_no_allocation(kBoard, "cpm-knee", "computed-torque", {"drive-fault:knee@2", "overruns:2@1"});
}

// A joint held on its healthy channel (firmware/safety/README.md, "Holding on the healthy
// channel"): the diagnosis, the switch to the joint sensor's state, the stop and the hold.
TEST(RealtimeRules, CycleNeverAllocatesWhileHoldingOnTheHealthyChannel) {
  for (const char* fault : {"encoder-freeze:ankle@1.5", "joint-sensor-stuck:ankle@1.5"}) {
    SessionOptions o;
    o.observe_after_fault_s = 1.0;
    const SessionResult r = expect_no_allocation(kBoard, "cpm-ankle", "computed-torque", {fault}, o);
    ASSERT_FALSE(r.faults.empty()) << fault;
    EXPECT_EQ(r.faults.front().category, StopCategory::k2) << fault << ": the scenario must really hold";
  }
}

// With joint sensors: the cross-check on every sample, through a mismatch and its fault.
TEST(RealtimeRules, CycleNeverAllocatesWithTheJointSensorCrossCheck) {
  test::JointSensorWorld* world = nullptr;
  SessionOptions o;
  o.edit_board = [](BoardConfig& b) { test::give_joint_sensors(b); };
  o.wrap_backend = [&world](std::unique_ptr<hal::RobotHardware> inner, const BoardConfig& b) {
    auto w = std::make_unique<test::JointSensorWorld>(std::move(inner), b, std::array<std::int32_t, 3>{7, -7, 1 << 30});
    world = w.get();
    return w;
  };
  expect_no_allocation(kBoard, "cpm-knee", "computed-torque", {}, o);
  class Jump final : public SessionProbe {
   public:
    test::JointSensorWorld** world;
    explicit Jump(test::JointSensorWorld** w) : world(w) {}
    void cycle_done(std::uint64_t index, double, Supervisor&, hal::PlantHardware*) noexcept override {
      if (index == 1500) (*world)->jump(1, 0.1);
    }
  } jump(&world);
  o.probe = &jump;
  ArmingHook hook(5);
  o.board_path = kBoard;
  o.exercise = "cpm-knee";
  o.test_hook = &hook;
  const std::uint64_t before = llrr::test::allocation_count();
  const SessionResult r = run_session(o);
  llrr::test::arm_allocation_counter(false);
  EXPECT_EQ(llrr::test::allocation_count() - before, 0u) << "heap allocation inside the cycle (joint-sensor fault)";
  ASSERT_FALSE(r.faults.empty());
  EXPECT_EQ(r.faults.front().code, FaultCode::kJointSensorMismatch);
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
  // The loop ran exactly as without the stall (same cycles), the ring kept the first 16
  // records and every other one was dropped and counted. (Virtual time never charges compute,
  // so overruns say nothing here: the monotonic-clock case below is the timing proof.)
  EXPECT_EQ(stalled.cycles, normal.cycles);
  EXPECT_EQ(stalled.telemetry_written, 16u);
  EXPECT_EQ(stalled.telemetry_dropped, stalled.cycles - 16u);
  ASSERT_EQ(stalled.telemetry.size(), 16u);
  EXPECT_DOUBLE_EQ(stalled.telemetry.front().t_s, 0.0);
  EXPECT_DOUBLE_EQ(stalled.rms_error_deg[1], normal.rms_error_deg[1]);  // stats never depend on telemetry
}

// The same on the monotonic clock, where a push that waited for the stalled consumer would
// stall the loop for good (the consumer resumes only once the loop has ended): the session
// still ends on time, with every record past the ring's 16 dropped and counted.
TEST(RealtimeRules, StalledTelemetryNeverBlocksTheLoopOnTheMonotonicClock) {
  SessionOptions o;
  o.board_path = kBoard;
  o.duration_s = 0.5;  // a hold on the real clock
  o.realtime = true;
  o.edit_board = [](BoardConfig& b) {
    b.telemetry_ring_capacity = 16;
    // A loaded machine's own overruns are not the question: neither overrun rule may end it.
    llrr::test::relax_for_real_clock(b);
  };
  o.stall_telemetry_consumer = true;
  const SessionResult stalled = run_session(o);
  ASSERT_TRUE(stalled.realtime);
  ASSERT_EQ(stalled.end, SessionEnd::kTelemetryLost) << stalled.reason;  // completed, records lost: exit 5
  EXPECT_GT(stalled.cycles, 16u);
  EXPECT_EQ(stalled.telemetry_written, 16u);
  EXPECT_EQ(stalled.telemetry_dropped, stalled.cycles - 16u);
  ASSERT_EQ(stalled.telemetry.size(), 16u);
  for (std::size_t k = 0; k < 16; ++k) EXPECT_LT(stalled.telemetry[k].t_s, 0.1) << "the oldest are kept";
  // Loop time, from the first cycle to the last, is the hold plus the enable sequence, the end
  // sequence (the rest move of the ankle's 48 deg at 10 deg/s, 4.8 s, + 0.3 s settle + 1 s ramp
  // + 0.3 s standstill: 6.4 s) and the disable: never the writer's (unbounded) stall.
  EXPECT_GE(stalled.duration_s, 0.5 + 6.0);
  EXPECT_LT(stalled.duration_s, 0.5 + 6.4 + 1.5);
}

}  // namespace
}  // namespace llrr::firmware
