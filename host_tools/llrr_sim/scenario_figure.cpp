#include "host_tools/llrr_sim/scenario_figure.h"

#include <cstdio>
#include <string>

namespace llrr::tools {
namespace {

plot::Panel joint_panel(const std::string& y_label, const char* prefix, const char* suffix,
                        const std::array<std::string, 3>& names) {
  plot::Panel p{y_label, {}};
  for (int j = 0; j < 3; ++j) {
    const std::string n = std::to_string(j + 1);
    p.series.push_back({std::string(prefix) + n + suffix, names[static_cast<std::size_t>(j)]});
  }
  return p;
}

}  // namespace

plot::Figure scenario_figure(const sim::ScenarioRequest& request) {
  const sim::ScenarioDefinition& sc = *request.scenario;
  // Bare drives are not hip/knee/ankle of a leg: label them as the paper's drives 1..3.
  const bool bare = !sc.options.links;
  std::array<std::string, 3> names = bare ? std::array<std::string, 3>{"drive 1", "drive 2", "drive 3"}
                                          : std::array<std::string, 3>{"hip q1", "knee q2", "ankle q3"};
  if (sc.options.motors) {
    for (std::size_t j = 0; j < 3; ++j) {
      char v[32];
      std::snprintf(v, sizeof v, " (%g V)", request.voltages_V[j]);
      names[j] += v;
    }
  }
  plot::Figure fig;
  // The run's actual start and step, since --q0 and --dt may override the definition.
  char run[128];
  std::snprintf(run, sizeof run, " [q0 = (%g, %g, %g) rad, dt = %g ms]", request.q0_rad[0], request.q0_rad[1],
                request.q0_rad[2], request.dt_s * 1e3);
  fig.title = std::string(sc.name) + ": " + std::string(sc.description) + run;
  fig.panels.push_back(joint_panel("joint angle (rad)", "q", "_rad", names));
  fig.panels.push_back(joint_panel("joint speed (rad/s)", "qd", "_rad_s", names));
  if (sc.options.motors) fig.panels.push_back(joint_panel("motor current (A)", "i", "_A", names));
  return fig;
}

}  // namespace llrr::tools
