// Firmware timing targets (README.md, "Measured figures"):
//  BM_ControlCycle      estimation + computed torque + supervisor for one cycle: <= 2 us.
//  BM_ClosedLoopSecond  one simulated second in the nominal world (boards/sim/worlds): the
//                       robot with the reference patient's leg, end stops, winding
//                       temperature, joint sensors and incremental encoders; the 1 kHz loop
//                       with the controller's model (robot + the profile's leg) + the plant at
//                       its 0.1 ms step, in virtual time: >= 150x faster than real time
//                       (counter x_realtime).
//  BM_CoastPrediction   fault 14's worst case in one cycle: every joint moving towards a hard
//                       limit whose coast passes it, so each joint is predicted twice (the coast,
//                       and the same pose at rest, each to its first turning point, as the
//                       supervisor asks), on the sim board's model with the reference patient's
//                       leg (counter steps: integration steps per cycle); BM_CoastToRest: one
//                       joint's full coast to rest, the bound of kSteps steps.
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <string>

#include "firmware/app/backend_factory.h"
#include "firmware/config/board_config.h"
#include "firmware/config/patient_profile.h"
#include "firmware/control/controller_factory.h"
#include "firmware/estimation/joint_estimator.h"
#include "firmware/loop/control_cycle.h"
#include "firmware/loop/control_loop.h"
#include "firmware/loop/virtual_clock.h"
#include "firmware/referencing/start_referencing.h"
#include "firmware/safety/coast_prediction.h"
#include "firmware/safety/supervisor.h"
#include "hal/plant/plant_hardware.h"

namespace {

using namespace llrr::firmware;
namespace hal = llrr::hal;

std::string repo_root() { return LLRR_SOURCE_DIR; }
const std::string kBoard = repo_root() + "/boards/sim/board.yaml";
const std::string kNominalWorld = repo_root() + "/boards/sim/worlds/nominal.yaml";

// The sim board in the nominal world with the reference patient attached (the session's
// defaults for a patient board), its joint sensors as the worlds mount them.
BoardConfig world_board() {
  BoardConfig b = load_board_config(kBoard);
  b.backend.plant.world = kNominalWorld;
  b.commissioning = false;
  b.encoders.absolute = false;
  if (!b.joint_sensors) {
    JointSensorBoardConfig s;
    s.backlash_rad = 0.3 * 3.14159265358979 / 180.0;
    s.tolerance_rad = 1.0 * 3.14159265358979 / 180.0;
    b.joint_sensors = s;
  }
  return b;
}

// The firmware of one session, wired by hand the way firmware/app/session.cpp does it:
// patient limits and the patient's leg in the controller's model, the plant in the world,
// the joints referenced to their joint sensors before the loop, the full supervisor.
struct Rig {
  BoardConfig board;
  PatientProfile patient = reference_patient_profile();
  std::unique_ptr<hal::PlantHardware> plant;
  VirtualClock clock;
  std::unique_ptr<JointEstimator> estimator;
  std::unique_ptr<JointController> controller;
  Supervisor supervisor;
  std::unique_ptr<ControlCycle> cycle;
  bool ok = false;

  // `in_world`: the nominal world with the patient; else the board as shipped.
  explicit Rig(bool in_world) : board(in_world ? world_board() : load_board_config(kBoard)) {
    const PatientProfile* leg = board.commissioning ? nullptr : &patient;
    if (leg != nullptr && apply_patient_limits(patient, board)) return;
    controller = make_controller("computed-torque", board.controller, controller_model(board, leg));
    plant = std::make_unique<hal::PlantHardware>(plant_hardware_config(board));
    if (!plant->start()) return;
    const ReferencingOutcome ref = reference_joints(board, *plant, clock);
    if (!ref.ok) return;
    board.estimator.zero_offset_counts = ref.zero_offset_counts;
    JointGeometry geometry = joint_geometry(board);
    geometry.joint_sensors = joint_sensor_geometry(board);
    geometry.coast_model = controller_model(board, leg);
    if (!supervisor.configure(board.limits, geometry)) return;
    estimator = std::make_unique<JointEstimator>(board.estimator);
    CyclePlan plan;
    plan.period_s = 1.0 / board.loop.rate_hz;
    plan.supply_V = board.supply_V;
    plan.direction = board.encoders.direction;
    plan.joint_sensors = geometry.joint_sensors;
    plan.duration_s = 1e9;  // hold: the lifecycle never ends on its own
    cycle = std::make_unique<ControlCycle>(plan, *estimator, *controller, supervisor, nullptr);
    ok = true;
  }
};

}  // namespace

static void BM_ControlCycle(benchmark::State& state) {
  Rig rig(false);
  if (!rig.ok) return state.SkipWithError("the rig could not be wired (limits or referencing)");
  VirtualClock& clock = rig.clock;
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
    // Feedback of a live cycle: fresh, stamped now (the supervisor checks the staleness of
    // both the motor sample and the joint-sensor sample).
    for (auto& j : fb.joints) {
      j.fresh = true;
      j.sample_time_ns = now;
      j.joint_sensor_fresh = true;  // every cycle: the worst case, the cross-check runs each time
      j.joint_sensor_time_ns = now;
    }
    rig.cycle->step(t, now, 0.001, 0, 0, fb, cmd, rec);
    benchmark::DoNotOptimize(cmd);
    t += 0.001;
    now += 1'000'000;
  }
  if (rig.supervisor.state() != SafetyState::kEnabled) {
    const std::string why = "left ENABLED while measuring: fault " +
                            std::to_string(static_cast<int>(rig.supervisor.first_fault().code)) +
                            " on joint " + std::to_string(rig.supervisor.first_fault().joint);
    state.SkipWithError(why.c_str());
  }
}
BENCHMARK(BM_ControlCycle);

static void BM_ClosedLoopSecond(benchmark::State& state) {
  for (auto _ : state) {
    state.PauseTiming();
    auto rig = std::make_unique<Rig>(true);
    if (!rig->ok) {
      state.ResumeTiming();
      state.SkipWithError("the rig could not be wired (limits or referencing)");
      break;
    }
    LoopOptions lo;
    lo.max_cycles = 1000;  // one simulated second at 1 kHz, on from the referencing's time
    ControlLoop loop(lo, rig->clock, *rig->plant, *rig->cycle, nullptr, nullptr);
    state.ResumeTiming();
    loop.run();
    benchmark::DoNotOptimize(rig->plant->plant().state());
    // Measured only if the second was the real thing: enabled, holding, no fault.
    if (rig->supervisor.state() != SafetyState::kEnabled) {
      state.SkipWithError("did not hold ENABLED");
      break;
    }
  }
  state.counters["x_realtime"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ClosedLoopSecond)->Unit(benchmark::kMillisecond)->UseRealTime();

static void BM_CoastPrediction(benchmark::State& state) {
  const BoardConfig board = load_board_config(kBoard);
  const PatientProfile patient = reference_patient_profile();
  CoastPredictor coast;
  coast.configure(controller_model(board, &patient), true);
  // Hip towards its extension limit, knee towards straight, ankle towards plantarflexion,
  // each fast enough for its coast to pass the limit (the upright board's hard limits).
  const Vec3 q(-95.0 * M_PI / 180, -5.0 * M_PI / 180, 40.0 * M_PI / 180);
  const Vec3 qd(-2.0, 3.0, -4.0);
  long steps = 0;
  for (auto _ : state) {
    for (std::size_t j = 0; j < 3; ++j) {
      const CoastPrediction moving = coast.predict(j, q, qd, CoastExtent::kFirstTurn);
      const CoastPrediction rest = coast.predict(j, q, Vec3::Zero(), CoastExtent::kFirstTurn);
      benchmark::DoNotOptimize(moving);
      benchmark::DoNotOptimize(rest);
      steps += moving.steps + rest.steps;
    }
  }
  state.counters["steps"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_CoastPrediction);

static void BM_CoastToRest(benchmark::State& state) {
  const BoardConfig board = load_board_config(kBoard);
  const PatientProfile patient = reference_patient_profile();
  CoastPredictor coast;
  coast.configure(controller_model(board, &patient), false);  // open bridges: the longest swing
  const Vec3 q(-95.0 * M_PI / 180, -5.0 * M_PI / 180, 40.0 * M_PI / 180);
  const Vec3 qd(-2.0, 0.0, 0.0);
  long steps = 0;
  for (auto _ : state) {
    const CoastPrediction p = coast.predict(0, q, qd);
    benchmark::DoNotOptimize(p);
    steps += p.steps;
  }
  state.counters["steps"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_CoastToRest);
