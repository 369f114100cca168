// Speed targets of the plant library (sim/README.md): BM_RigidDynamics <= 150 ns,
// BM_PlantStep and BM_PlantStepWorld <= 1 us, BM_Simulate10s >= 100x real time (counter "rtf").
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <string>

#include "sim/dynamics/rigid_model.h"
#include "sim/plant/plant.h"
#include "sim/world/plant_world.h"
#include "sim/world/world_yaml.h"

namespace {

using llrr::sim::Plant;
using llrr::sim::PlantOptions;
using llrr::sim::PlantState;
using llrr::sim::RigidModel;
using llrr::sim::RigidTerms;
using llrr::sim::RobotParams;
using llrr::sim::Vec3;

// A ring of distinct states, so the compiler cannot hoist the work out of the loop and the
// branch predictor does not see one state forever.
constexpr std::size_t kStates = 64;

std::array<Vec3, kStates> make_ring(double scale, double phase) {
  std::array<Vec3, kStates> r{};
  for (std::size_t k = 0; k < kStates; ++k) {
    const double s = static_cast<double>(k) + phase;
    r[k] = Vec3(scale * std::sin(0.37 * s), scale * std::cos(0.71 * s + 0.3), scale * std::sin(1.13 * s + 1.1));
  }
  return r;
}

void BM_RigidDynamics(benchmark::State& state) {
  const RigidModel model{RobotParams{}};
  const auto qs = make_ring(1.5, 0.0);
  const auto qds = make_ring(2.0, 5.0);
  RigidTerms out;
  std::size_t k = 0;
  for (auto _ : state) {
    model.compute(qs[k], qds[k], out);
    benchmark::DoNotOptimize(out);
    benchmark::ClobberMemory();
    k = (k + 1) % kStates;
  }
}
BENCHMARK(BM_RigidDynamics);

// One RK4 step of the full plant (links, rotor inertia, friction, motors) from a fresh
// moving state each iteration. The reset (a 72-byte copy) stays inside the timed region:
// PauseTiming costs far more than it and would swamp the figure.
void BM_PlantStep(benchmark::State& state) {
  Plant plant(RobotParams{}, PlantOptions{});
  const auto qs = make_ring(1.0, 0.0);
  const auto qds = make_ring(1.5, 3.0);
  const auto us = make_ring(10.0, 7.0);
  std::size_t k = 0;
  for (auto _ : state) {
    plant.reset(PlantState{qs[k], qds[k], 0.1 * us[k]});
    plant.set_voltage(us[k]);
    plant.step();
    benchmark::DoNotOptimize(plant.state());
    k = (k + 1) % kStates;
  }
}
BENCHMARK(BM_PlantStep);

// Same, without the pause/resume overhead: the plant runs on from its own state while the
// voltages vary (what the simulator does).
void BM_PlantStepContinuous(benchmark::State& state) {
  Plant plant(RobotParams{}, PlantOptions{});
  plant.reset(PlantState{Vec3(-1.2, 0.4, 0.2), Vec3::Zero(), Vec3::Zero()});
  const auto us = make_ring(10.0, 7.0);
  std::size_t k = 0;
  for (auto _ : state) {
    plant.set_voltage(us[k / 16 % kStates]);
    plant.step();
    benchmark::DoNotOptimize(plant.state());
    ++k;
  }
}
BENCHMARK(BM_PlantStepContinuous);

// The spastic world (the nominal one plus spastic knee and ankle), with an effort script and a
// helping patient on the hip on top: every part of the environment is on (leg, end stops,
// winding temperature, passive, spastic and voluntary torque).
llrr::sim::World bench_world() {
  llrr::sim::World w = llrr::sim::load_world(std::string(LLRR_SOURCE_DIR) + "/boards/sim/worlds/spastic.yaml");
  llrr::sim::EffortScript& e = w.patient.effort[0];
  e.time.count = 3;
  e.time.x = {0.0, 1.0, 2.0};
  e.time.torque_Nm = {0.0, 2.0, 0.0};
  e.assist_gain_Nm_s_rad = 0.5;
  return w;
}

// BM_PlantStep in the world: the same ring of states and voltages, centred on the standing
// neutral, so the ring crosses the patient's ROM ends and the end stops.
void BM_PlantStepWorld(benchmark::State& state) {
  const llrr::sim::World w = bench_world();
  Plant plant(llrr::sim::plant_robot_params(w), PlantOptions{}, llrr::sim::environment_from(w));
  const Vec3 neutral(-1.5708, 0.0, 1.5708);
  auto qs = make_ring(1.0, 0.0);
  for (auto& q : qs) q += neutral;
  const auto qds = make_ring(1.5, 3.0);
  const auto us = make_ring(10.0, 7.0);
  std::size_t k = 0;
  for (auto _ : state) {
    plant.reset(PlantState{qs[k], qds[k], 0.1 * us[k]});
    plant.set_voltage(us[k]);
    plant.step();
    benchmark::DoNotOptimize(plant.state());
    k = (k + 1) % kStates;
  }
}
BENCHMARK(BM_PlantStepWorld);

// The world plant running on from its own state (catches, contacts and heating happen).
void BM_PlantStepWorldContinuous(benchmark::State& state) {
  const llrr::sim::World w = bench_world();
  Plant plant(llrr::sim::plant_robot_params(w), PlantOptions{}, llrr::sim::environment_from(w));
  plant.reset(PlantState{Vec3(-1.2, -0.4, 1.6), Vec3::Zero(), Vec3::Zero()});
  const auto us = make_ring(10.0, 7.0);
  std::size_t k = 0;
  for (auto _ : state) {
    plant.set_voltage(us[k / 16 % kStates]);
    plant.step();
    benchmark::DoNotOptimize(plant.state());
    ++k;
  }
}
BENCHMARK(BM_PlantStepWorldContinuous);

// 10 s of the full plant at the default step under a sinusoidal drive on every joint.
void BM_Simulate10s(benchmark::State& state) {
  const RobotParams params{};
  const PlantOptions options{};
  constexpr double kDuration_s = 10.0;
  for (auto _ : state) {
    Plant plant(params, options);
    plant.reset(PlantState{Vec3(-1.4, 0.3, 0.1), Vec3::Zero(), Vec3::Zero()});
    const auto n = static_cast<long>(std::lround(kDuration_s / options.dt_s));
    for (long s = 0; s < n; ++s) {
      const double t = plant.time_s();
      plant.set_voltage(Vec3(6.0 * std::sin(2.0 * t), 4.0 * std::sin(3.0 * t + 1.0), 2.0 * std::sin(5.0 * t)));
      plant.step();
    }
    benchmark::DoNotOptimize(plant.state());
  }
  // Simulated seconds per wall-clock second.
  state.counters["rtf"] = benchmark::Counter(kDuration_s * static_cast<double>(state.iterations()),
                                             benchmark::Counter::kIsRate);
}
// Real time: "faster than real time" is about the wall clock.
BENCHMARK(BM_Simulate10s)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
