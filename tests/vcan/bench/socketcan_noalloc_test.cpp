// The SocketCAN backend's read() and write(), the calls the control cycle makes, never
// allocate: counted on the calling thread (tests/support/allocation_counter.h: operator new
// and the C allocator) over cycles with healthy drives, and with the drives gone silent,
// where read() takes its timeout and staleness path.
#include <gtest/gtest.h>

#include <cstdint>

#include "hal/socketcan/socketcan_hardware.h"
#include "tests/support/allocation_counter.h"
#include "tests/vcan/bench/bench_support.h"

namespace llrr {
namespace {

hal::SocketcanConfig backend_config() { return bench::bench_backend_config(); }

TEST(SocketcanNoAlloc, ReadAndWriteNeverAllocateWithHealthyOrSilentDrives) {
  bench::EmulatorThread emu(bench::bench_emulator_config());
  hal::SocketcanHardware hw(backend_config());
  ASSERT_TRUE(hw.start()) << hw.error();
  hal::Feedback fb;
  hal::Command cmd;
  hal::TimeNs t = 0;
  auto cycle = [&](float duty) {
    for (auto& j : cmd.joints) {
      j.enable = true;
      j.duty = duty;
    }
    const hal::IoStatus w = hw.write(t, t + 1'000'000, cmd);
    t += 1'000'000;
    const hal::IoStatus r = hw.read(t, fb);
    return w == hal::IoStatus::kOk && r == hal::IoStatus::kOk;
  };
  // Lazy first-use state; under emulation an answer may come late (a cycle that is not kOk):
  // timing is not what this test is about.
  for (int k = 0; k < 20; ++k) cycle(0.0f);

  std::uint64_t healthy = 0;
  {
    llrr::test::CountAllocations count;
    int ok = 0;
    for (int k = 0; k < 300; ++k) ok += cycle(0.05f * static_cast<float>(k % 7)) ? 1 : 0;
    healthy = count.count();
    EXPECT_GT(ok, 0) << "the drives answered";
  }
  EXPECT_EQ(healthy, 0u) << "heap allocations in 300 read/write cycles with the drives answering";
  for (const auto& j : fb.joints) EXPECT_NE(j.status & hal::status::kEnabled, 0);

  emu.stop();  // the drives go silent: read() waits, then reports stale samples
  std::uint64_t silent = 0;
  {
    llrr::test::CountAllocations count;
    for (int k = 0; k < 20; ++k) cycle(0.0f);
    silent = count.count();
  }
  EXPECT_EQ(silent, 0u) << "heap allocations in read/write cycles with the drives silent";
  for (const auto& j : fb.joints) EXPECT_FALSE(j.fresh);
  hw.stop();
}

}  // namespace
}  // namespace llrr
