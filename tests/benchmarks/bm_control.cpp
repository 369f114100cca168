// Cost of one controller update (the real-time path), per controller.
#include <benchmark/benchmark.h>

#include "firmware/control/computed_torque_controller.h"
#include "firmware/control/impedance_controller.h"
#include "firmware/control/pid_controller.h"
#include "firmware/estimation/joint_estimator.h"

namespace {

using namespace llrr::firmware;

template <class Controller>
void run_controller(benchmark::State& st, Controller& c) {
  JointState s;
  s.q_rad = Vec3(0.1, -0.6, 1.6);
  s.qd_rad_s = Vec3(0.3, -0.5, 0.2);
  Reference r;
  r.q_rad = s.q_rad + Vec3(0.001, -0.002, 0.001);
  r.qd_rad_s = s.qd_rad_s;
  r.qdd_rad_s2 = Vec3(1.0, -2.0, 0.5);
  c.reset(s);
  for (auto _ : st) {
    benchmark::DoNotOptimize(s);
    ControlOutput out = c.update(s, r, 1e-3);
    benchmark::DoNotOptimize(out);
    s.q_rad[0] += 1e-9;  // keep the input changing
  }
}

void BM_ComputedTorque(benchmark::State& st) {
  ComputedTorqueController c(ComputedTorqueConfig{}, 24.0, llrr::sim::RobotParams{});
  run_controller(st, c);
}
BENCHMARK(BM_ComputedTorque);

void BM_ImpedanceUpdate(benchmark::State& st) {
  ImpedanceController c(ImpedanceConfig{}, 24.0, llrr::sim::RobotParams{});
  run_controller(st, c);
}
BENCHMARK(BM_ImpedanceUpdate);

void BM_PidUpdate(benchmark::State& st) {
  PidController c(PidConfig{}, 24.0);
  run_controller(st, c);
}
BENCHMARK(BM_PidUpdate);

void BM_JointEstimatorUpdate(benchmark::State& st) {
  JointEstimator est;
  llrr::hal::Feedback fb;
  for (auto& j : fb.joints) j.fresh = true;
  est.reset(fb);
  std::int32_t c = 0;
  for (auto _ : st) {
    for (auto& j : fb.joints) j.encoder_counts = c;
    c += 3;
    JointState s = est.update(fb, 1e-3);
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_JointEstimatorUpdate);

}  // namespace
