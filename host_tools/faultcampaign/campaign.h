#pragma once
// A randomized fault campaign: N llrr-firmware sessions drawn from a seed, run J at a time,
// each judged by session_check.h; the record is DIR/sessions.csv, DIR/summary.json and
// DIR/campaign.png (host_tools/faultcampaign/README.md). Not real-time.
#include <cstdint>
#include <string>
#include <vector>

#include "host_tools/faultcampaign/campaign_plan.h"
#include "host_tools/faultcampaign/session_check.h"

namespace llrr::tools::faultcampaign {

struct CampaignOptions {
  std::string board;
  std::size_t sessions = 200;
  std::uint64_t seed = 1;
  int jobs = 2;
  std::string out_dir;
  std::string firmware;                 // llrr-firmware; empty: next to this program
  std::vector<std::string> worlds;      // empty: the board's own world
  std::vector<std::string> exercises;   // empty: cpm-knee, cpm-ankle and the board's exercises/
  std::vector<std::string> controllers; // empty: pid, computed-torque, impedance
  double observe_after_fault_s = 5.0;
  double timeout_s = 300.0;
  bool keep_all = false;                // keep every session's folder, not only violating ones
  bool plots = true;
};

struct CampaignTotals {
  std::size_t sessions = 0;
  std::size_t violating = 0;
  double wall_s = 0.0;
};

// Throws std::runtime_error / sim::yaml::ConfigError for a board it cannot read.
CampaignSpace campaign_space(const CampaignOptions& o, LatencyContext& latency);
// Runs the campaign, writes its files, prints progress and each violating session's command.
CampaignTotals run_campaign(const CampaignOptions& o);

}  // namespace llrr::tools::faultcampaign
