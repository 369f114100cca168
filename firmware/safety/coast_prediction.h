#pragma once
// Where a joint goes if its drive is cut now: the supervisor's hard-limit prediction (fault
// 14, firmware/safety/README.md "Hard limit").
//
// A cut drive's bridge either shorts the windings (dynamic braking, `disabled_bridge: brake`)
// or opens every switch (`float`). With the windings shorted the back-EMF drives a current
// i = -Ke Kg qd / R through them (their L / R, ~2 ms, is far below the coast's time scale),
// which brakes the joint with Kg Km i = -(Kg^2 Km Ke / R) qd; floating, nothing does. On top
// come the joint's friction (viscous b, Coulomb Fc, static Fs) and gravity, which a cut does
// not switch off. The other joints are taken as held where they are (they keep their power
// after a joint-scope cut). Joint j alone then moves as one rigid body about a fixed axis:
//
//   J qdd = -G(q) - (Kg^2 Km Ke / R [brake only] + b) qd - Fc sgn(qd)
//
// J = M_jj + Kg^2 Im is constant (a planar chain's M_jj depends only on the joints distal to
// j, which are held; the Coriolis term of a single moving joint, (1/2) dM_jj/dq_j qd^2, is
// zero), and gravity on a rigid body turning about a fixed axis is a sinusoid of the angle
// turned through: G(q_j + d) = G_0 cos d + G_90 sin d, with G_0 = G(q) and G_90 = G(q + pi/2
// e_j), two evaluations of the controller's model per prediction.
//
// Integration: the damped part is solved exactly over each step (an exponential integrator),
// the gravity and Coulomb forcing is taken at the step's midpoint (second order), so the
// scheme is exact in the linear case (no gravity, no Coulomb friction: q + qd J / b) and
// stable for any damping (a cut ankle's J / b is 5 ms) with a fixed number of steps. The
// horizon is long enough for the motion to settle (kHorizonTimeConstants of J / b: the
// momentum's reach is complete to e^-20; at least kMinHorizon_s for a slow sink under
// gravity) and short enough per step for the gravity's own time scale (kStepsPerGravityRadian
// steps per radian of sqrt(|G| / J) t; a pendulum's first turning point, the extreme, comes
// within half its period, a few percent of that horizon). A turning point (qd reaching 0) is
// found exactly within its step; there static friction holds the joint when |G| <= Fs
// (settled), or gravity starts it back the other way. Not settled at the horizon: a joint
// still sinking under gravity (or swinging, with open bridges); the extremes are those reached
// by then.
//
// Real-time: predict() is noexcept, allocates nothing, and does at most kSteps steps (two
// sin/cos pairs each) after two gravity and one mass-matrix evaluation; the supervisor asks
// only for the first turning point (CoastExtent::kFirstTurn), which most coasts reach in a
// few steps.
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>

#include "firmware/control/control_types.h"
#include "sim/dynamics/rigid_model.h"
#include "sim/params/robot_params.h"

namespace llrr::firmware {

// How far predict() integrates: to rest (or the horizon), or only to the first turning point,
// the furthest the joint gets in the direction it moves (each later swing that way is
// smaller: the motion only loses energy, and a 1-DOF joint's reach is bounded by it).
enum class CoastExtent : std::uint8_t { kToRest, kFirstTurn };

struct CoastPrediction {
  double q_min_rad = 0.0;  // smallest / largest angle over the coast, the start included
  double q_max_rad = 0.0;
  double q_end_rad = 0.0;  // where it is at rest (settled), or at the horizon
  double qd_end_rad_s = 0.0;
  double horizon_s = 0.0;  // the time integrated (until at rest, or the whole horizon)
  bool settled = false;    // came to rest and stays (static friction carries gravity there)
  int steps = 0;           // integration steps used (<= CoastPredictor::kSteps)
};

class CoastPredictor {
 public:
  // Why 96 steps are enough: the exact exponential makes the damping itself step-size free
  // (any J / b, the linear case exact at any step), so only the forcing's change over a step
  // matters, and the step is at most 1 / kStepsPerGravityRadian of the gravity's own time
  // constant sqrt(J / |G|): a quarter radian of a pendulum's phase per step, for a second-order
  // scheme an error ~ 1e-3 of the swing. The unit tests hold the prediction to the
  // plant's, integrated at 10 kHz with its full motor, friction and stiction model, and to the
  // linear case's exact q + qd J / b.
  static constexpr int kSteps = 96;
  static constexpr double kHorizonTimeConstants = 20.0;  // e^-20 of the momentum's reach left
  static constexpr double kMinHorizon_s = 1.0;
  static constexpr double kStepsPerGravityRadian = 4.0;

  // Non-real-time. `model`: the controller's (the robot description with the patient's leg);
  // `windings_shorted`: the board's disabled_bridge is brake (true) or float (false).
  void configure(const sim::RobotParams& model, bool windings_shorted) noexcept;
  bool configured() const noexcept { return model_.has_value(); }

  // Real-time. Joint j's coast from the estimated state (q, qd) with its drive cut and the
  // other joints held at q. Unconfigured or j out of range: the start, settled.
  CoastPrediction predict(std::size_t j, const Vec3& q_rad, const Vec3& qd_rad_s,
                          CoastExtent extent = CoastExtent::kToRest) const noexcept;

  // The joint's total damping with its drive cut (N m s): Kg^2 Km Ke / R (brake) + b.
  double damping_Nm_s(std::size_t j) const noexcept { return damping_[j]; }
  // Its inertia in the coast at pose q (kg m^2): M_jj(q) + Kg^2 Im.
  double inertia_kg_m2(std::size_t j, const Vec3& q_rad) const noexcept;
  // The torque joint j's drive gives to hold the pose q at rest (the model's gravity, N m; 0
  // unconfigured). Real-time.
  double holding_torque_Nm(std::size_t j, const Vec3& q_rad) const noexcept {
    return model_ && j < 3 ? model_->gravity(q_rad)[static_cast<Eigen::Index>(j)] : 0.0;
  }
  bool windings_shorted() const noexcept { return shorted_; }
  // Below this speed a joint counts as at rest (the model's stiction band, rad/s).
  double rest_band_rad_s() const noexcept { return band_rad_s_; }

 private:
  std::optional<sim::RigidModel> model_;
  bool shorted_ = true;
  std::array<double, 3> reflected_{};  // Kg^2 Im
  std::array<double, 3> damping_{};
  std::array<double, 3> coulomb_{};
  std::array<double, 3> static_{};
  double band_rad_s_ = 0.0;
};

}  // namespace llrr::firmware
