// Exercise validation does not grow with repetitions: cpm-knee (5 s a cycle) validated for
// 1, 10, 100 and 1000 repetitions, bounded (what compile_exercise does) and, up to 100,
// exhaustive (every repetition walked) for comparison; and the drive feasibility check of
// the same plans. Counter plan_samples: the points of the plan evaluated.
#include <benchmark/benchmark.h>

#include <limits>

#include "firmware/exercise/exercise.h"
#include "firmware/exercise/exercise_player.h"
#include "firmware/exercise/feasibility.h"
#include "firmware/exercise/validation.h"

namespace {

using namespace llrr::firmware;

std::unique_ptr<ExercisePlayer> cpm_knee(int repetitions) {
  Exercise ex = load_exercise("cpm-knee");
  ex.cpm.repetitions = repetitions;
  const Posture posture = Posture::supine();
  return make_exercise_player(ex, posture, default_exercise_limits(posture), posture.to_model_rad(Vec3::Zero()));
}

void validation(benchmark::State& state, bool exhaustive) {
  const auto p = cpm_knee(static_cast<int>(state.range(0)));
  const ExerciseLimits limits = default_exercise_limits(Posture::supine());
  ValidationWork work;
  for (auto _ : state) {
    auto verdict = validate(*p, limits, {std::numeric_limits<double>::infinity(), exhaustive, &work});
    benchmark::DoNotOptimize(verdict);
  }
  state.counters["plan_samples"] = static_cast<double>(work.plan_samples);
}

void feasibility(benchmark::State& state) {
  const auto p = cpm_knee(static_cast<int>(state.range(0)));
  DriveFeasibilityLimits drives;
  drives.current_max_A = {20.0, 20.0, 20.0};
  std::uint64_t samples = 0;
  for (auto _ : state) {
    auto verdict = check_drive_feasibility(*p, llrr::sim::RobotParams{}, drives, "supine",
                                           {std::numeric_limits<double>::infinity(), false, &samples});
    benchmark::DoNotOptimize(verdict);
  }
  state.counters["plan_samples"] = static_cast<double>(samples);
}

}  // namespace

static void BM_ValidateBounded(benchmark::State& state) { validation(state, false); }
static void BM_ValidateExhaustive(benchmark::State& state) { validation(state, true); }
static void BM_DriveFeasibilityBounded(benchmark::State& state) { feasibility(state); }
BENCHMARK(BM_ValidateBounded)->Arg(1)->Arg(10)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ValidateExhaustive)->Arg(1)->Arg(10)->Arg(100)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DriveFeasibilityBounded)->Arg(1)->Arg(10)->Arg(1000)->Unit(benchmark::kMillisecond);
