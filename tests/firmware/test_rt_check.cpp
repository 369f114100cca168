// The pacing grid (CyclePacer) and llrr-rtcheck's measurement and verdict, on a clock whose
// wake-ups are late by a scripted amount: every figure is then known in advance.
#include <gtest/gtest.h>

#include <map>
#include <thread>

#include "firmware/loop/cycle_pacer.h"
#include "firmware/loop/overrun_window.h"
#include "firmware/loop/realtime_setup.h"
#include "firmware/rtcheck/rt_check.h"

namespace llrr::firmware {
namespace {

constexpr hal::TimeNs kP = 1'000'000;  // 1 kHz

TEST(CyclePacer, CountsTheStartTimesACycleOverran) {
  CyclePacer p(kP);
  p.start(0);
  EXPECT_EQ(p.finish(400'000), 0);  // due 0, ended within its period
  EXPECT_EQ(p.next_ns(), kP);
  EXPECT_EQ(p.finish(2 * kP), 0);  // ended exactly at the next start: on time
  EXPECT_EQ(p.next_ns(), 2 * kP);
  EXPECT_EQ(p.finish(3 * kP + 1), 1);  // ran 1 ns into the next slot
  EXPECT_EQ(p.next_ns(), 3 * kP);      // that slot starts at once, late
  // A stall from 3 ms to 6.5 ms passes the start times 4, 5 and 6 ms.
  EXPECT_EQ(p.finish(6 * kP + kP / 2), 3);
  EXPECT_EQ(p.next_ns(), 6 * kP);  // still on the grid
  EXPECT_EQ(p.finish(6 * kP + 10), 0);
  EXPECT_EQ(p.next_ns(), 7 * kP);
}

// A cycle that wakes after later start times passed counts them at its wake, in the cycle
// that shows them, and runs in the latest; its own overrun is then counted from there.
TEST(CyclePacer, CountsTheStartTimesPassedBeforeACycleWoke) {
  CyclePacer p(kP);
  p.start(0);
  EXPECT_EQ(p.late(kP / 2), 0);  // within its own slot
  EXPECT_EQ(p.late(kP), 0);      // reached the next start exactly: not missed
  EXPECT_EQ(p.next_ns(), 0);
  EXPECT_EQ(p.late(3 * kP + kP / 2), 3);  // woke at 3.5 ms: 1, 2 and 3 ms had passed
  EXPECT_EQ(p.next_ns(), 3 * kP);
  EXPECT_EQ(p.finish(3 * kP + kP / 2 + 10), 0);  // its own work fits before 4 ms
  EXPECT_EQ(p.next_ns(), 4 * kP);
}

TEST(OverrunWindow, SumsTheLastWCyclesMissedStartTimes) {
  OverrunWindow w;
  w.configure(4);
  EXPECT_EQ(w.add(1), 1);
  EXPECT_EQ(w.add(0), 1);
  EXPECT_EQ(w.add(3), 4);
  EXPECT_EQ(w.add(0), 4);
  EXPECT_EQ(w.add(0), 3);  // the first cycle's 1 left the window
  EXPECT_EQ(w.add(2), 5);
  EXPECT_EQ(w.add(0), 2);  // the 3 left
  w.configure(100000);     // clamped to the fixed storage
  for (int k = 0; k < OverrunWindow::kMaxCycles; ++k) w.add(1);
  EXPECT_EQ(w.total(), OverrunWindow::kMaxCycles);
  EXPECT_EQ(w.add(1), OverrunWindow::kMaxCycles);
}

// Wakes `late[k]` after the k-th requested time (0 when absent).
class LateClock final : public hal::Clock {
 public:
  explicit LateClock(std::map<int, hal::TimeNs> late) : late_(std::move(late)) {}
  hal::TimeNs now() noexcept override { return now_; }
  void sleep_until(hal::TimeNs t) noexcept override {
    const auto it = late_.find(k_++);
    now_ = std::max(now_, t + (it == late_.end() ? 0 : it->second));
  }

 private:
  std::map<int, hal::TimeNs> late_;
  hal::TimeNs now_ = 0;
  int k_ = 0;
};

RtCheckOptions one_second() {
  RtCheckOptions o;
  o.rate_hz = 1000.0;
  o.duration_s = 1.0;
  o.max_consecutive_overruns = 5;
  o.stale_timeout_ms = 3.0;
  return o;
}

TEST(RtCheck, OnTimeMachinePasses) {
  LateClock clock({});
  RtCheckResult r;
  run_paced_empty_loop(one_second(), clock, r);
  judge_rt_check(one_second(), r);
  EXPECT_EQ(r.cycles, 1000u);
  EXPECT_EQ(r.overruns, 0u);
  EXPECT_EQ(r.latency.max(), 0);
  EXPECT_TRUE(r.pass) << r.reason;
}

TEST(RtCheck, MeasuresLatencyAndCountsAStallAsTheSlotsItLost) {
  // Cycle 100 wakes 3.5 ms late: it overruns the start times of the next three slots. Cycle
  // 500 wakes 0.4 ms late: no overrun.
  LateClock clock({{100, 3'500'000}, {500, 400'000}});
  RtCheckResult r;
  run_paced_empty_loop(one_second(), clock, r);
  EXPECT_EQ(r.latency.max(), 3'500'000);
  EXPECT_EQ(r.overruns, 1u);
  EXPECT_EQ(r.missed_periods, 3u);
  EXPECT_EQ(r.longest_overrun_run, 1);
  // The slot after the stall starts at once, 0.5 ms after its grid time: also late.
  // Every other cycle woke on time.
  EXPECT_EQ(r.latency.count_below(DurationHistogram::kBinNs), 1000u - 3u);  // and cycle 500
  judge_rt_check(one_second(), r);
  EXPECT_FALSE(r.pass);
  EXPECT_NE(r.reason.find("stale timeout is 3.000 ms"), std::string::npos) << r.reason;
}

TEST(RtCheck, FailsOnTheBoardsRunOfConsecutiveOverruns) {
  std::map<int, hal::TimeNs> late;
  for (int k = 200; k < 205; ++k) late[k] = 1'200'000;  // five cycles each waking 1.2 ms late
  LateClock clock(late);
  RtCheckResult r;
  run_paced_empty_loop(one_second(), clock, r);
  EXPECT_GE(r.longest_overrun_run, 5);
  judge_rt_check(one_second(), r);
  EXPECT_FALSE(r.pass);
  EXPECT_NE(r.reason.find("consecutive overruns"), std::string::npos) << r.reason;
  // The same machine against a board that tolerates more passes (the latency alone is fine).
  RtCheckOptions lenient = one_second();
  lenient.max_consecutive_overruns = 50;
  judge_rt_check(lenient, r);
  EXPECT_TRUE(r.pass) << r.reason;
}

TEST(RealtimeThread, RunsTheBodyAndReportsWhatItGot) {
  RealtimeRequest rq;
  rq.fifo_priority = 0;  // nothing privileged asked: must succeed everywhere
  rq.lock_memory = false;
  std::thread::id body_thread;
  const RealtimeReport rep = run_realtime_thread(rq, [&] { body_thread = std::this_thread::get_id(); });
  EXPECT_NE(body_thread, std::thread::id{});
  EXPECT_NE(body_thread, std::this_thread::get_id());  // a thread of its own
  EXPECT_TRUE(rep.warning.empty()) << rep.warning;
  EXPECT_FALSE(rep.fifo);
}

}  // namespace
}  // namespace llrr::firmware
