#pragma once
// Which parts of the model the simulated plant switches on, and its step. Plain data beside
// the robot's parameters, so that a board file's plant section can be read without linking
// the plant itself (sim/README.md, "Libraries").
namespace llrr::sim {

// The paper's scenarios switch these.
// links=false: three independent bare drives, M = diag(Kg^2 Im) whatever rotor_inertia says
// (a bare drive without its rotor has no inertia at all).
struct PlantOptions {
  bool links = true;          // rigid-body chain (M, C, G); false: three independent bare drives
  bool gravity = true;        // G(q) (only with links)
  bool rotor_inertia = true;  // Kg^2 Im added to the diagonal
  bool friction = true;       // Coulomb + viscous + stiction
  bool motors = true;         // motor circuits; false: i is held at 0 and no motor torque
  double dt_s = 1e-4;         // RK4 step
};

}  // namespace llrr::sim
