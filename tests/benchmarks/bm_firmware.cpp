// Firmware timing targets (README.md, "Measured figures"):
//  BM_ControlCycle      estimation + computed torque + supervisor for one cycle: <= 2 us.
//  BM_ClosedLoopSecond  one simulated second, 1 kHz loop + plant at its 0.1 ms step, in
//                       virtual time: >= 80x faster than real time (counter x_realtime).
#include <benchmark/benchmark.h>

#include <memory>
#include <string>

#include "firmware/app/backend_factory.h"
#include "firmware/config/board_config.h"
#include "firmware/control/controller_factory.h"
#include "firmware/estimation/joint_estimator.h"
#include "firmware/loop/control_cycle.h"
#include "firmware/loop/control_loop.h"
#include "firmware/loop/virtual_clock.h"
#include "firmware/safety/supervisor.h"
#include "hal/plant/plant_hardware.h"

namespace {

using namespace llrr::firmware;
namespace hal = llrr::hal;

// llrr_benchmarks has no LLRR_SOURCE_DIR: find the repository from this file's own path.
std::string repo_root() {
  const std::string f = __FILE__;
  return f.substr(0, f.rfind("/tests/benchmarks/"));
}
const std::string kBoard = repo_root() + "/boards/sim/board.yaml";

// The firmware of one session, wired by hand the way firmware/app/session.cpp does it.
struct Rig {
  BoardConfig board = load_board_config(kBoard);
  std::unique_ptr<hal::PlantHardware> plant;
  JointEstimator estimator{board.estimator};
  std::unique_ptr<JointController> controller = make_controller("computed-torque", board.controller, board.robot);
  Supervisor supervisor;
  std::unique_ptr<ControlCycle> cycle;

  Rig() {
    // The same wiring as a session (firmware/app): plant from the board, full supervisor.
    plant = std::make_unique<hal::PlantHardware>(plant_hardware_config(board));
    supervisor.configure(board.limits, joint_geometry(board));
    CyclePlan plan;
    plan.period_s = 1.0 / board.loop.rate_hz;
    plan.supply_V = board.supply_V;
    plan.duration_s = 1e9;  // hold: the lifecycle never ends on its own
    cycle = std::make_unique<ControlCycle>(plan, estimator, *controller, supervisor, nullptr);
  }
};

}  // namespace

static void BM_ControlCycle(benchmark::State& state) {
  Rig rig;
  VirtualClock clock;
  LoopOptions lo;
  lo.max_cycles = 300;  // through enabling into ENABLED, holding the pose
  ControlLoop loop(lo, clock, *rig.plant, *rig.cycle, nullptr, nullptr);
  loop.run();
  if (rig.supervisor.state() != SafetyState::kEnabled) state.SkipWithError("did not reach ENABLED");
  hal::Feedback fb{};
  rig.plant->read(clock.now(), fb);
  hal::Command cmd{};
  TelemetryRecord rec{};
  double t = 0.3;
  hal::TimeNs now = clock.now();
  for (auto _ : state) {
    // Feedback of a live cycle: fresh, stamped now (the supervisor checks staleness).
    for (auto& j : fb.joints) j.sample_time_ns = now;
    rig.cycle->step(t, now, 0.001, 0, fb, cmd, rec);
    benchmark::DoNotOptimize(cmd);
    t += 0.001;
    now += 1'000'000;
  }
  if (rig.supervisor.state() != SafetyState::kEnabled) state.SkipWithError("left ENABLED while measuring");
}
BENCHMARK(BM_ControlCycle);

static void BM_ClosedLoopSecond(benchmark::State& state) {
  for (auto _ : state) {
    state.PauseTiming();
    auto rig = std::make_unique<Rig>();
    VirtualClock clock;
    LoopOptions lo;
    lo.max_cycles = 1000;  // one simulated second at 1 kHz
    ControlLoop loop(lo, clock, *rig->plant, *rig->cycle, nullptr, nullptr);
    state.ResumeTiming();
    loop.run();
    benchmark::DoNotOptimize(rig->plant->plant().state());
  }
  state.counters["x_realtime"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ClosedLoopSecond)->Unit(benchmark::kMillisecond)->UseRealTime();
