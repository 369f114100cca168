#pragma once
// Reproducible random states and parameter sets for the sim tests.
#include <cmath>
#include <numbers>
#include <random>

#include "sim/dynamics/rigid_model.h"
#include "sim/params/robot_params.h"

namespace llrr::sim::testing {

class Random {
 public:
  explicit Random(std::uint64_t seed) : rng_(seed) {}
  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }
  Vec3 vec(double lo, double hi) { return Vec3(uniform(lo, hi), uniform(lo, hi), uniform(lo, hi)); }

  // Links of random size and mass, COM anywhere on the link, about half of them with an
  // explicit inertia about the COM instead of the slender rod's, gravity of random direction.
  RobotParams params() {
    RobotParams p;
    for (auto& l : p.links) {
      l.mass_kg = uniform(0.1, 6.0);
      l.length_m = uniform(0.1, 0.8);
      l.com_m = uniform(0.0, l.length_m);
      if (uniform(0.0, 1.0) < 0.5) l.inertia_com_kg_m2 = uniform(0.0, 0.3);
    }
    const double angle = uniform(-std::numbers::pi, std::numbers::pi);
    const double g = uniform(1.0, 20.0);
    p.gravity_m_s2 = {g * std::cos(angle), g * std::sin(angle)};
    return p;
  }

 private:
  std::mt19937_64 rng_;
};

}  // namespace llrr::sim::testing
