#pragma once
// The supervisor against the real plant (sim::Plant through hal::PlantHardware, the sim
// board's robot, drives and encoders), for checks whose physics matter: the frozen-encoder
// back-EMF cross-check must be tested against a motor it does not model exactly (sampled,
// quantised current; RK4 electrical and mechanical dynamics; gravity, friction), not one
// scripted from its own equation. Virtual time, 1 kHz, one read, supervise, write per step.
//
// Control is deliberately simple: a joint with a set `voltage_V` gets it; one listed in
// `move` follows a velocity (back-EMF feed
// forward plus a proportional term on the *estimated* velocity, so a frozen encoder makes it
// push harder, as a real loop would), the others hold their start pose with a PD law. The
// reference handed to the supervisor is the estimate for a moving joint (no tracking error)
// with the commanded velocity, the hold pose for the others.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "firmware/app/backend_factory.h"
#include "firmware/config/board_config.h"
#include "firmware/estimation/joint_estimator.h"
#include "firmware/safety/command_gate.h"
#include "firmware/safety/enable_refusal.h"
#include "firmware/safety/supervisor.h"
#include "hal/plant/plant_hardware.h"

namespace llrr::firmware::test {

class PlantRig {
 public:
  static constexpr hal::TimeNs kPeriod_ns = 1'000'000;
  static constexpr double kPeriod_s = 1e-3;

  PlantRig() : board_(without_joint_sensors(load_board_config(std::string(LLRR_SOURCE_DIR) + "/boards/sim/board.yaml"))),
               estimator_(board_.estimator) {
    limits = board_.limits;
    limits.frozen_encoder_cycles = 20;  // the acceptance figure (the sim board ships 100)
    geometry = joint_geometry(board_);
    plant_ = std::make_unique<hal::PlantHardware>(plant_hardware_config(board_));
    plant_->start();
    configured = sup.configure(limits, geometry);
    plant_->read(now_ns, fb);
    estimator_.reset(fb);
    state = estimator_.update(fb, kPeriod_s);
    hold_q_rad = state.q_rad;
  }

  // The back-EMF heuristic guards boards without joint sensors (with them the supervisor
  // leaves it off: the joint-sensor cross-check measures the joint itself). Such a board
  // knows its pose from absolute encoders (or a homing run): here the sim board's robot alone
  // through the plant without a world, whose counts are absolute.
  static BoardConfig without_joint_sensors(BoardConfig b) {
    b.backend.plant.world.clear();
    b.joint_sensors.reset();
    b.encoders.absolute = true;
    b.commissioning = true;
    return b;
  }

  hal::PlantHardware& plant() { return *plant_; }
  const BoardConfig& board() const { return board_; }
  const sim::PlantState& truth() const { return plant_->plant().state(); }
  const MotorModel& motor(std::size_t j) const { return geometry.motors[j]; }

  // How far the frozen-encoder detector's back-EMF travel may be from the true travel of
  // joint j over the k samples since mark_window(j), from what it cannot see exactly:
  //  - each current sample is off by up to half the sensor's resolution q, which enters
  //    through R (k trapezoid steps) and through L (the difference of two samples);
  //  - the trapezoid of two samples is not the integral of the current between them. Over a
  //    period, U held, the joint's speed changing by dw at a steady rate, the current is a
  //    ramp (which the trapezoid integrates exactly) plus an exponential with tau = L / R
  //    whose change over the period is di + Ke Kg dw / R; the trapezoid overestimates that
  //    exponential's integral by c dt times its change, with
  //    c = ((1 + e^-x) / 2 - (1 - e^-x) / x) / (1 - e^-x), x = dt / tau (0.038 here). So
  //    R |trapezoid - integral| <= c dt (R |di| + Ke Kg |dw|) per period, summed with the
  //    measured |di| (each off by up to q) and the plant's true |dw|.
  double frozen_travel_bound_rad(std::size_t j, int k) const {
    const MotorModel& m = geometry.motors[j];
    const double q = plant_->config().current_resolution_A;
    const double x = kPeriod_s * m.resistance_Ohm / m.inductance_H, e = std::exp(-x);
    const double c = (0.5 * (1.0 + e) - (1.0 - e) / x) / (1.0 - e);
    const double flux_V_s = m.resistance_Ohm * 0.5 * q * k * kPeriod_s + m.inductance_H * q +
                            c * kPeriod_s *
                                (m.resistance_Ohm * (sum_abs_di_A_[j] + k * q) +
                                 m.back_emf_V_s * m.gear_ratio * sum_abs_dqd_rad_s_[j]);
    return flux_V_s / (m.back_emf_V_s * m.gear_ratio);
  }
  void mark_window(std::size_t j) {
    sum_abs_di_A_[j] = 0.0;
    sum_abs_dqd_rad_s_[j] = 0.0;
  }

  // One cycle: the plant runs the last period under the last command, the drives report,
  // the estimate, the control law and the supervisor follow, the command goes out.
  SupervisorVerdict step() {
    now_ns += kPeriod_ns;
    const Vec3 i_before = state.current_A;
    const Vec3 qd_before = truth().qd_rad_s;
    plant_->read(now_ns, fb);
    state = estimator_.update(fb, kPeriod_s);
    for (Eigen::Index j = 0; j < 3; ++j) {
      const auto u = static_cast<std::size_t>(j);
      sum_abs_di_A_[u] += std::fabs(state.current_A[j] - i_before[j]);
      sum_abs_dqd_rad_s_[u] += std::fabs(truth().qd_rad_s[j] - qd_before[j]);
    }
    Reference ref;
    ControlOutput out;
    for (Eigen::Index j = 0; j < 3; ++j) {
      const MotorModel& m = geometry.motors[static_cast<std::size_t>(j)];
      double u = 0.0;
      if (std::isfinite(voltage_V[j])) {
        u = voltage_V[j];
        ref.q_rad[j] = state.q_rad[j];
        ref.qd_rad_s[j] = qd_target_rad_s[j];
      } else if (move[static_cast<std::size_t>(j)]) {
        u = m.back_emf_V_s * m.gear_ratio * qd_target_rad_s[j] + kVelocityGain_V_s * (qd_target_rad_s[j] - state.qd_rad_s[j]);
        ref.q_rad[j] = state.q_rad[j];
        ref.qd_rad_s[j] = qd_target_rad_s[j];
      } else {
        u = kHoldGain_V * (hold_q_rad[j] - state.q_rad[j]) - kHoldDamping_V_s * state.qd_rad_s[j];
        ref.q_rad[j] = hold_q_rad[j];
      }
      out.voltage_V[j] = std::clamp(u, -board_.supply_V, board_.supply_V);
    }
    SupervisorInput in;
    in.now_ns = now_ns;
    in.feedback = &fb;
    in.state = state;
    in.reference = ref;
    in.output = out;
    verdict = sup.update(in);
    hal::Command cmd = make_command(verdict, out, board_.supply_V);
    for (std::size_t j = 0; j < 3; ++j) cmd.joints[j].duty *= static_cast<float>(board_.encoders.direction[j]);
    plant_->write(now_ns, now_ns + kPeriod_ns, cmd);
    applied_V = out.voltage_V;
    if (!verdict.output_allowed) applied_V.setZero();
    // A cut joint's bridge is off: its terminals see no drive voltage.
    for (std::size_t j = 0; j < 3; ++j) {
      if (!cmd.joints[j].enable) applied_V[static_cast<Eigen::Index>(j)] = 0.0;
    }
    ++cycle;
    return verdict;
  }

  // DISABLED -> RUNNING through the enable sequence; holds the pose reached.
  bool run() {
    step();  // the supervisor must have seen feedback before it accepts an enable
    if (!sup.request_enable()) {
      ADD_FAILURE() << "enable refused: " << describe_enable_block(sup.enable_block(), limits);
      return false;
    }
    for (int i = 0; i < 50 && sup.state() != SafetyState::kEnabled; ++i) step();
    if (sup.state() != SafetyState::kEnabled) return false;
    hold_q_rad = state.q_rad;
    step();
    return sup.request_run() && step().output_allowed;
  }

  // Steps until a new fault; the cycles taken (1 = the next step), or -1 after max_cycles.
  // `each` sees every step's truth before the fault check.
  template <typename F>
  int cycles_until_fault(int max_cycles, F each) {
    for (int i = 1; i <= max_cycles; ++i) {
      const SupervisorVerdict v = step();
      each(i);
      if (v.new_fault) return i;
    }
    return -1;
  }

  Supervisor sup;
  SafetyLimits limits{};
  JointGeometry geometry{};
  bool configured = false;
  std::array<bool, 3> move{};
  Vec3 qd_target_rad_s = Vec3::Zero();
  // Finite: this joint's terminal voltage, as set, with the reference at the estimate moving
  // at qd_target (a limb held against a moving reference).
  Vec3 voltage_V = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
  Vec3 hold_q_rad = Vec3::Zero();
  JointState state{};
  hal::Feedback fb{};
  SupervisorVerdict verdict{};
  Vec3 applied_V = Vec3::Zero();  // terminal voltage commanded for the period that follows
  hal::TimeNs now_ns = 0;
  long cycle = 0;

 private:
  static constexpr double kVelocityGain_V_s = 20.0;
  static constexpr double kHoldGain_V = 200.0;
  static constexpr double kHoldDamping_V_s = 10.0;

  BoardConfig board_;
  JointEstimator estimator_;
  std::unique_ptr<hal::PlantHardware> plant_;
  std::array<double, 3> sum_abs_di_A_{};
  std::array<double, 3> sum_abs_dqd_rad_s_{};
};

}  // namespace llrr::firmware::test
