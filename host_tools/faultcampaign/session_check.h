#pragma once
// The invariants every campaign session must keep, judged from what the session wrote
// (summary.json, its `truth` block: the plant's true angles and end-stop contact) and how the
// process ended. Independent of the firmware's own verdicts: a fault is "detected" when
// summary.json records any fault at or after the injection, and the bound it is judged
// against is the documented latency (host_tools/faultcampaign/README.md). Not real-time.
#include <optional>
#include <string>
#include <vector>

#include "host_tools/faultcampaign/campaign_plan.h"

namespace llrr::tools::faultcampaign {

// How the child process ended.
struct ProcessEnd {
  bool timed_out = false;
  int exit_code = -1;  // valid when !signalled && !timed_out
  int signal = 0;      // nonzero: killed by this signal
  double wall_s = 0.0;
};

struct FaultOutcome {
  std::string spec;
  bool applied = false;                // it happened before any other fault had latched
  std::optional<double> latency_s;     // first recorded fault at or after it, minus its time
  std::optional<double> bound_s;       // documented latency bound; none: judged by the margins
};

struct SessionVerdict {
  std::string outcome;  // completed | fault | refused | error | crash | hang | stopped | record-loss
  std::string first_fault;  // name of the first recorded fault, "" if none
  std::string reason;       // summary.json's reason (why it was refused or ended)
  std::vector<FaultOutcome> faults;
  std::optional<double> min_margin_deg;  // over the three joints (negative: past a hard limit)
  double end_stop_peak_Nm = 0.0;         // over the three joints
  std::optional<bool> standstill;        // truth.standstill.reached, when recorded
  std::optional<double> max_moved_after_off_deg;
  std::vector<std::string> violations;   // empty: the session kept every invariant
};

struct LatencyContext {
  double period_s = 0.001;               // the loop's period
  int overruns_threshold = 5;            // loop.max_consecutive_overruns
  double joint_sensor_period_s = 0.005;  // the world's joint-sensor sample period
};

// The documented detection bound of a drawn fault, or none where detection depends on
// motion (a frozen encoder or a stuck joint sensor is only visible once the joint moves;
// noise may stay inside the tolerance): those are judged by the margins alone.
std::optional<double> latency_bound_s(const DrawnFault& f, const LatencyContext& c);

// `summary_json`: the file's text, or empty when the session wrote none.
SessionVerdict check_session(const SessionPlan& plan, const ProcessEnd& end, const std::string& summary_json,
                             const LatencyContext& c);

}  // namespace llrr::tools::faultcampaign
