#include "firmware/exercise/plan_windows.h"

#include <algorithm>

namespace llrr::firmware {

PlanScope plan_scope(double duration_s, const PlanRepetition& rep, double until_s, double margin_s, bool exhaustive) {
  PlanScope s;
  s.end_s = std::max(0.0, std::min(duration_s, until_s));
  // Not a number of copies that leaves a middle one out, or asked for everything: one window.
  if (exhaustive || rep.count < 3 || !(rep.period_s > 0.0)) {
    s.windows.push_back({0.0, s.end_s});
    return s;
  }
  const double first_end = rep.start_s + rep.period_s + margin_s;
  const double last_begin = rep.start_s + static_cast<double>(rep.count - 1) * rep.period_s - margin_s;
  std::vector<PlanWindow> w{{0.0, first_end}, {last_begin, s.end_s}};
  // Cut short before the last copy: the session ends in a middle copy, whose points (and the
  // stop from its end) are the first copy's; the stop from exactly end_s is still walked.
  if (s.end_s < last_begin) w[1] = {std::max(0.0, s.end_s - margin_s), s.end_s};
  for (PlanWindow x : w) {
    x.end_s = std::min(x.end_s, s.end_s);
    if (x.begin_s > x.end_s) continue;
    if (!s.windows.empty() && x.begin_s <= s.windows.back().end_s) {
      s.windows.back().end_s = std::max(s.windows.back().end_s, x.end_s);
    } else {
      s.windows.push_back(x);
    }
  }
  s.skips = s.windows.size() > 1;
  s.repeat_begin_s = rep.start_s;
  s.repeat_end_s = rep.start_s + rep.period_s;
  return s;
}

}  // namespace llrr::firmware
