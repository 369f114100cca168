#include "firmware/safety/coast_prediction.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace llrr::firmware {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double sign_of(double x) noexcept { return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : 0.0); }

// cos and sin of an angle d, carried along as d changes: turning by a small step costs a few
// multiplications instead of two library calls (the Taylor terms up to the fifth power are
// within 4e-7 for steps up to 0.25 rad; larger steps call the library).
struct Angle {
  double c = 1.0, s = 0.0;
  Angle turned(double delta) const noexcept {
    double cd, sd;
    if (std::fabs(delta) <= 0.25) {
      const double d2 = delta * delta;
      cd = 1.0 - d2 * (0.5 - d2 / 24.0);
      sd = delta * (1.0 - d2 * (1.0 / 6.0 - d2 / 120.0));
    } else {
      cd = std::cos(delta);
      sd = std::sin(delta);
    }
    return {c * cd - s * sd, s * cd + c * sd};
  }
};

// The damped motion J v' = -b v + f under a constant torque f, over t from (d0, v0), solved
// exactly: with E = 1 - e^(-l t), l = b / J, phi = E / l and psi = (t - phi) / l,
//   v(t) = v0 (1 - E) + (f / J) phi,   d(t) = d0 + v0 phi + (f / J) psi.
// phi and psi by series where l t is small (b = 0 included: phi = t, psi = t^2 / 2).
struct Flow {
  double lambda, inv_J;
  struct Step {
    double decay, phi, psi;  // 1 - E, phi, psi over one t
  };
  Step over(double t) const noexcept {
    const double x = lambda * t;
    if (x < 1e-4) {
      return {1.0 - x * (1.0 - x * 0.5), t * (1.0 - x * (0.5 - x / 6.0)), t * t * (0.5 - x * (1.0 / 6.0 - x / 24.0))};
    }
    const double E = -std::expm1(-x);
    const double phi = E / lambda;
    return {1.0 - E, phi, (t - phi) / lambda};
  }
  void at(const Step& c, double d0, double v0, double f, double& d, double& v) const noexcept {
    const double a = f * inv_J;
    v = v0 * c.decay + a * c.phi;
    d = d0 + v0 * c.phi + a * c.psi;
  }
  // When v reaches 0 from v0 under f (f opposing v0), measured from the step's start.
  double zero_time(double v0, double f, double b) const noexcept {
    if (b > 0.0) return std::log1p(-b * v0 / f) / lambda;
    return -v0 / (f * inv_J);
  }
};

}  // namespace

void CoastPredictor::configure(const sim::RobotParams& model, bool windings_shorted) noexcept {
  model_.emplace(model);
  shorted_ = windings_shorted;
  band_rad_s_ = std::fmax(model.stiction_velocity_band_rad_s, 0.0);
  for (std::size_t j = 0; j < 3; ++j) {
    const sim::DriveParams& d = model.drives[j];
    reflected_[j] = d.gear_ratio * d.gear_ratio * d.rotor_inertia_kg_m2;
    // Shorted windings: the back-EMF Ke Kg qd drives i = -Ke Kg qd / R, whose torque at the
    // joint is Kg Km i (the README's brake_time derivation).
    const double electrical =
        windings_shorted && d.resistance_Ohm > 0.0
            ? d.gear_ratio * d.gear_ratio * d.torque_constant_Nm_A * d.back_emf_V_s / d.resistance_Ohm
            : 0.0;
    damping_[j] = electrical + std::fmax(d.viscous_friction_Nm_s, 0.0);
    coulomb_[j] = std::fmax(d.coulomb_friction_Nm, 0.0);
    static_[j] = std::fmax(d.static_friction_Nm, coulomb_[j]);
  }
}

double CoastPredictor::inertia_kg_m2(std::size_t j, const Vec3& q_rad) const noexcept {
  if (!model_ || j >= 3) return 0.0;
  const auto k = static_cast<Eigen::Index>(j);
  return model_->mass_matrix(q_rad)(k, k) + reflected_[j];
}

CoastPrediction CoastPredictor::predict(std::size_t j, const Vec3& q_rad, const Vec3& qd_rad_s,
                                        CoastExtent extent) const noexcept {
  CoastPrediction p;
  if (j >= 3) return p;
  const auto k = static_cast<Eigen::Index>(j);
  const double q0 = q_rad[k];
  double v = qd_rad_s[k];
  p.q_min_rad = p.q_max_rad = p.q_end_rad = q0;
  p.qd_end_rad_s = v;
  if (!model_ || !std::isfinite(q0) || !std::isfinite(v)) {
    p.settled = !model_;
    return p;
  }

  const double J = inertia_kg_m2(j, q_rad);
  const double b = damping_[j], Fc = coulomb_[j], Fs = static_[j];
  Vec3 q90 = q_rad;
  q90[k] += 0.5 * std::numbers::pi;
  const double G0 = model_->gravity(q_rad)[k];
  const double G90 = model_->gravity(q90)[k];
  auto gravity = [G0, G90](const Angle& a) noexcept { return G0 * a.c + G90 * a.s; };
  const Flow flow{b / J, 1.0 / J};

  // The horizon: the momentum's decay (kHorizonTimeConstants J / b), at least kMinHorizon_s for a sink under
  // gravity, at most kSteps steps of a quarter radian of the gravity's own phase; without
  // damping and gravity, the Coulomb stop J |v| / Fc.
  const double amplitude = std::hypot(G0, G90);
  double horizon = b > 0.0 ? std::fmax(kHorizonTimeConstants * J / b, kMinHorizon_s) : kInf;
  if (amplitude > 0.0) horizon = std::fmin(horizon, kSteps / (kStepsPerGravityRadian * std::sqrt(amplitude / J)));
  if (!std::isfinite(horizon) && Fc > 0.0) horizon = 1.01 * J * std::fabs(v) / Fc;
  if (!std::isfinite(horizon)) {
    // Nothing stops it: it goes on for ever the way it moves.
    if (v > 0.0) p.q_max_rad = kInf;
    if (v < 0.0) p.q_min_rad = -kInf;
    return p;
  }
  const double h = horizon / kSteps;
  const Flow::Step half = flow.over(0.5 * h), full = flow.over(h);

  double d = 0.0;  // the angle turned through since the cut
  double t = 0.0;
  double s = sign_of(v);  // the Coulomb friction's direction: against the motion
  auto stuck_at = [&](double g) noexcept {
    // At rest: static friction carries gravity, or gravity starts it the other way.
    if (std::fabs(g) <= Fs) return true;
    s = sign_of(-g);
    return false;
  };
  Angle at{};  // cos, sin of d
  bool settled = v == 0.0 && stuck_at(gravity(at));
  int steps = 0;
  bool turned = false;
  while (!settled && steps < kSteps && !(turned && extent == CoastExtent::kFirstTurn)) {
    ++steps;
    const double f0 = -gravity(at) - Fc * s;
    double dm, vm;
    flow.at(half, d, v, f0, dm, vm);
    const double f = -gravity(at.turned(dm - d)) - Fc * s;
    double d1, v1;
    flow.at(full, d, v, f, d1, v1);
    if (v != 0.0 && sign_of(v1) != sign_of(v)) {
      // A turning point inside the step: where the velocity reaches 0 under this torque.
      double tz = flow.zero_time(v, f, b);
      if (!(tz >= 0.0 && tz <= h)) tz = h;
      double vz;
      flow.at(flow.over(tz), d, v, f, d1, vz);
      v1 = 0.0;
      t += tz;
      settled = stuck_at(gravity(at.turned(d1 - d)));
      turned = true;
    } else {
      t += h;
      if (v == 0.0) s = sign_of(v1);
    }
    at = at.turned(d1 - d);
    d = d1;
    v = v1;
    p.q_min_rad = std::fmin(p.q_min_rad, q0 + d);
    p.q_max_rad = std::fmax(p.q_max_rad, q0 + d);
  }
  p.q_end_rad = q0 + d;
  p.qd_end_rad_s = v;
  p.horizon_s = t;
  p.settled = settled;
  p.steps = steps;
  return p;
}

}  // namespace llrr::firmware
