#pragma once
// The limit-aware controlled stop's bounds (firmware/trajectory/soft_stop.h): where each
// joint's stop must end at the latest, and what deceleration its actuator can promise, from
// the robot description (the controller's model: the robot with the patient's leg) and the
// board's limits. Non-real-time (once per session); derivation in firmware/safety/README.md,
// "Controlled stop near a limit".
#include <array>

#include "firmware/safety/supervisor.h"
#include "firmware/trajectory/soft_stop.h"
#include "sim/params/robot_params.h"

namespace llrr::firmware {

// How far inside the hard limit a stop ends at the latest: room for the joint's overshoot of
// its reference as it comes to rest, and for the estimate's noise, before the hard-limit checks.
inline constexpr double kStopLimitMargin_rad = 1.0 * 3.14159265358979323846 / 180.0;
// How far inside the hard limit the stop keeps its linear coast envelope q + qd brake_time_s
// (room for a joint cut on the stop's way by another fault; the supervisor's own gravity-aware
// prediction, fault 14, is not asked during a stop): room for the estimate to run ahead of the
// reference.
inline constexpr double kStopPredictionSlack_rad = 0.5 * 3.14159265358979323846 / 180.0;
// The grid over the hard range the worst cases are taken on, and the headroom added to them
// for what lies between its points.
inline constexpr int kStopBoundGridPoints = 37;
inline constexpr double kStopBoundGridHeadroom = 0.02;

// Per joint: bound = [hard_min + margin, hard_max - margin], the predicted crossing kept within
// [hard_min + slack, hard_max - slack] with the board's brake_time_s;
// torque = min(torque_max_Nm (NaN/inf: none), current_max_A x Kg x Km) at the joint; budgets
// = torque - worst-case gravity pushing towards that limit over the hard range of all joints;
// inertia and Coriolis bounds = max |M_jk| (+ Im Kg^2 on the diagonal) and max |h_jkl| there.
SoftStopLimits controlled_stop_limits(const sim::RobotParams& model, const SafetyLimits& limits,
                                      const std::array<double, 3>& torque_max_Nm,
                                      double margin_rad = kStopLimitMargin_rad);

}  // namespace llrr::firmware
