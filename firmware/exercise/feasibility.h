#pragma once
// Can the drives perform the exercise? A plan may fit every kinematic limit (validation.h) and
// still need more voltage than the supply gives, or more current than the supervisor allows:
// then the session would start, saturate and end in a fault with the leg moving. This check
// runs before anything is enabled, from the robot model. Not real-time (it allocates).
//
// Per sample of the nominal reference (model q, qd, qdd), the steady drive demand of joint j:
//   tau = (M(q) + diag(Kg^2 Im)) qdd + C(q, qd) qd + G(q) + b qd + Fc s
//         s = sign(qd) when |qd| >= the stiction band, else sign(everything else): at (near) rest
//         the direction friction acts in is unknown, so Fc is added as a margin against the drive
//   i   = tau / (Kg Km)
//   U   = R i + Ke Kg qd + L di/dt     (di/dt of the smooth part, i.e. without the Coulomb step,
//                                        by finite difference between samples; small: 9 mV at
//                                        the supine cpm-knee peak)
// and it is compared with voltage_margin * supply_V and current_margin * current_max_A[j].
// The defaults below are what run_session() uses; README.md ("Drive feasibility") says why the
// voltage margin is 95 % and not 90 %.
//
// Heat: with `winding` set, the currents above also drive the supervisor's own winding
// estimate (firmware/safety/winding_thermal.h: the same model, settings and start at the
// worst-case ambient), over the hold before the plan and the whole plan, every 1 ms; a plan
// whose estimate would reach the trip temperature is refused before anything moves, rather
// than stopped mid-exercise by fault 33 with the limb raised. Middle copies of a repeating plan
// reuse the first copy's currents, so this costs no inverse dynamics per repetition (only a
// few flops per millisecond of plan, bounded by the board's max_session_s).
//
// Soft stops are NOT refused on: a stop lasts 0.25-0.3 s and is only ever requested to end a
// session; when it asks for more than the drive has (the hip briefly needs 25 V when the knee
// brakes in supine cpm-knee), the hip's output saturates for part of the stop while the leg
// comes to rest (not measured in closed loop). drive_demand() still reports them.
#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>

#include "firmware/safety/winding_thermal.h"
#include "sim/params/robot_params.h"

namespace llrr::firmware {

class ExercisePlayer;

struct DriveFeasibilityLimits {
  double supply_V = 24.0;
  // Fraction of supply_V the steady demand may use; the rest is the feedback's headroom. 0.95:
  // 0.9 would refuse even holding the straight leg still on the supine board (22.7 V of 24 V).
  double voltage_margin = 0.95;
  std::array<double, 3> current_max_A{};  // per joint (the board's limits.<joint>.current_max_A)
  double current_margin = 0.9;  // fraction of current_max_A the demand may use
  // Per joint: the board's limits.<joint>.torque_max_Nm (joint side; infinity: no cap), which
  // the controllers' output stage enforces: a plan needing more could not be followed.
  std::array<double, 3> torque_max_Nm{std::numeric_limits<double>::infinity(),
                                      std::numeric_limits<double>::infinity(),
                                      std::numeric_limits<double>::infinity()};
  // The board's motor_thermal: the winding estimate the supervisor trips on (fault 33).
  std::optional<WindingThermalSettings> winding;
};

// Where one joint's demand peaks. t_s is player time; for a soft stop, stop_t0_s is when it
// was requested (t_s = stop_t0_s + time into the stop), otherwise negative.
struct DrivePeak {
  double value = 0.0;  // |V| or |A|
  double t_s = 0.0;
  double stop_t0_s = -1.0;
};

struct JointDriveDemand {
  DrivePeak voltage_V;
  DrivePeak current_A;
};

// The peak steady demand of each joint over the plan (soft start and exercise sampled every
// sample_period_s) and, if include_soft_stops, over a soft stop requested every
// stop_check_period_s along it (32 samples per stop, as validation does). Of a repeating plan
// only the first and last copy are walked (validation.h), unless exhaustive.
std::array<JointDriveDemand, 3> drive_demand(const ExercisePlayer& player, const llrr::sim::RobotParams& robot,
                                             bool include_soft_stops = true, double sample_period_s = 0.001,
                                             double stop_check_period_s = 0.005, bool exhaustive = false);

struct FeasibilityOptions {
  double until_s = std::numeric_limits<double>::infinity();  // the session ends by then
  bool exhaustive = false;                    // walk every repetition (for tests)
  std::uint64_t* plan_samples = nullptr;      // the number of plan points walked (for tests)
  double hold_before_s = 0.0;                 // the session holds the start pose this long first
  std::array<double, 3>* peak_winding_C = nullptr;  // the predicted peak estimate (for tests)
};

// std::nullopt when every sample fits; otherwise a message naming the exercise, the posture,
// the first joint that fails and its worst point, e.g.
//   exercise 'gait' is beyond the hip drive in the supine posture: it needs 36.8 V (limit 95 %
//   of the 24 V supply = 22.8 V) and 24.4 A at t = 1.416 s during the exercise (model q = ...)
// or, for a torque cap (checked before the voltage and the current),
//   exercise 'cpm-knee' is beyond the hip drive in the supine posture: it needs 28.70 N m, above
//   its torque cap of 27.4 N m (limits.hip.torque_max_Nm, or the patient profile's) at t = ...
// or, when the voltage and current fit but the heat does not,
//   exercise 'cpm-knee' would overheat the hip motor in the supine posture: its winding
//   estimate reaches the 145 C trip at t = 4.2 s during the exercise (...)
// Samples the plan (soft start + exercise) every 1 ms, as drive_demand() does, on the
// validation's stretches: the first and last copy of a repeating plan, up to until_s.
std::optional<std::string> check_drive_feasibility(const ExercisePlayer& player, const llrr::sim::RobotParams& robot,
                                                   const DriveFeasibilityLimits& limits,
                                                   const std::string& posture_name,
                                                   const FeasibilityOptions& options = {});

}  // namespace llrr::firmware
