#pragma once
// The paper-style figure of a scenario run: angles, speeds and (with motors) currents.
#include "host_tools/plot/plot.h"
#include "sim/scenarios/run.h"

namespace llrr::tools {

plot::Figure scenario_figure(const sim::ScenarioRequest& request);

}  // namespace llrr::tools
