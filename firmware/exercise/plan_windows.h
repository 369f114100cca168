#pragma once
// Which stretches of an exercise's plan the pre-start checks must walk, so that their cost does
// not grow with the number of repetitions. A plan is [soft start][first copy]...[last copy]
// [the rest], the copies identical (a CPM cycle, a full gait period): every point of a middle
// copy is a point of the first, and so is every soft stop requested from it (a stop depends
// only on the state it starts from). So the checks walk
//   [0, first copy's end + margin]   soft start, first copy and the join to the second,
//   [last copy's start - margin, end] the join before the last copy, the last copy, what follows,
// where end is the plan's end, or the session's end when it is cut short (--duration), and the
// soft stop from end. Samples stay on the exhaustive walk's grid (k * period from t = 0).
// Not real-time.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace llrr::firmware {

// `count` back-to-back copies of [start_s, start_s + period_s), player time. count <= 1 or
// period_s <= 0: nothing repeats.
struct PlanRepetition {
  double start_s = 0.0;
  double period_s = 0.0;
  int count = 1;
};

struct PlanWindow {
  double begin_s = 0.0;
  double end_s = 0.0;
};

struct PlanScope {
  std::vector<PlanWindow> windows;  // sorted, disjoint, within [0, end_s]; the last ends at end_s
  double end_s = 0.0;               // the last instant checked: plan end or until_s
  // Copies were left out: the first one, [repeat_begin_s, repeat_end_s], stands for them.
  bool skips = false;
  double repeat_begin_s = 0.0;
  double repeat_end_s = 0.0;
};

// The stretches to walk for a plan lasting duration_s. until_s < duration_s cuts it short;
// margin_s widens each window around the copies' joins; exhaustive: the whole [0, end].
PlanScope plan_scope(double duration_s, const PlanRepetition& repetition, double until_s, double margin_s,
                     bool exhaustive);

// Calls visit(index, t_s, first_of_window) for every grid time t = index * dt_s (the last one
// clamped to scope.end_s) that the windows cover, including the grid point at or before each
// window's start and the one at or after its end; each grid point once, in time order.
template <typename Visit>
std::uint64_t for_each_grid_time(const PlanScope& scope, double dt_s, Visit&& visit) {
  const auto last = static_cast<std::int64_t>(std::ceil(scope.end_s / dt_s));
  std::int64_t next = 0;
  std::uint64_t visited = 0;
  for (const PlanWindow& w : scope.windows) {
    const std::int64_t i0 = std::max(next, static_cast<std::int64_t>(std::floor(w.begin_s / dt_s)));
    const std::int64_t i1 = std::min(last, static_cast<std::int64_t>(std::ceil(w.end_s / dt_s)));
    for (std::int64_t i = i0; i <= i1; ++i) {
      visit(i, std::min(scope.end_s, static_cast<double>(i) * dt_s), i == i0);
      ++visited;
    }
    next = std::max(next, i1 + 1);
  }
  return visited;
}

}  // namespace llrr::firmware
