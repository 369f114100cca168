// The homing cycle keeps the real-time rules: a whole homing run of the homing test board
// (tests/closed_loop/homing/board.yaml, its world of the robot alone) with every
// HomingCycle::step() under the allocation counter makes no heap allocation, and ends homed.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>

#include "firmware/app/backend_factory.h"
#include "firmware/config/board_config.h"
#include "firmware/loop/virtual_clock.h"
#include "firmware/referencing/homing.h"
#include "firmware/referencing/start_referencing.h"
#include "tests/support/allocation_counter.h"

namespace llrr::firmware {
namespace {

TEST(HomingRealtime, AWholeHomingRunAllocatesNothingInItsCycles) {
  const BoardConfig board =
      load_board_config(std::string(LLRR_SOURCE_DIR) + "/tests/closed_loop/homing/board.yaml");
  Backend backend = make_backend(board);
  ASSERT_TRUE(backend.hardware->start());
  HomingCycle cycle(homing_plan(board));
  VirtualClock clock;
  const auto period_ns = static_cast<hal::TimeNs>(std::llround(1e9 / board.loop.rate_hz));
  hal::Feedback fb{};
  hal::Command cmd{};
  std::uint64_t allocations = 0, cycles = 0;
  hal::TimeNs now = clock.now();
  while (!cycle.done() && cycles < 200000) {
    now += period_ns;
    clock.sleep_until(now);
    backend.hardware->read(now, fb);
    {
      llrr::test::CountAllocations count;
      cycle.step(now, 1e-9 * static_cast<double>(period_ns), 0, fb, cmd);
      allocations += count.count();
    }
    backend.hardware->write(now, now + period_ns, cmd);
    ++cycles;
  }
  backend.hardware->stop();
  EXPECT_EQ(cycle.phase(), HomingCycle::Phase::kDone) << homing_failure_name(cycle.failure());
  EXPECT_GT(cycles, 1000u);
  EXPECT_EQ(allocations, 0u) << "over " << cycles << " cycles";
}

}  // namespace
}  // namespace llrr::firmware
