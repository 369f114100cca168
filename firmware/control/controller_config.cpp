#include "firmware/control/controller_config.h"

#include "sim/yaml/config_reader.h"

namespace llrr::firmware {
namespace {

using llrr::sim::yaml::ConfigReader;

void visit_pid(ConfigReader& r, PidConfig& c) {
  r.numbers("kp_V_rad", c.kp_V_rad, 0.0, 1.0e4, "V/rad");
  r.numbers("ki_V_rad_s", c.ki_V_rad_s, 0.0, 1.0e6, "V/(rad s)");
  r.numbers("kd_V_s_rad", c.kd_V_s_rad, 0.0, 1.0e3, "V s/rad");
  std::string d = c.derivative == PidConfig::Derivative::kOnError ? "error" : "measurement";
  r.choice("derivative", d, {"error", "measurement"});
  c.derivative = d == "error" ? PidConfig::Derivative::kOnError : PidConfig::Derivative::kOnMeasurement;
  r.number("derivative_filter_Hz", c.derivative_filter_Hz, 0.0, 500.0, "Hz");
  r.numbers("integrator_limit_V", c.integrator_limit_V, 0.0, 100.0, "V");
  r.number("anti_windup_gain_1_s", c.anti_windup_gain_1_s, 0.0, 1.0e4, "1/s");
  r.numbers("kv_V_s_rad", c.kv_V_s_rad, 0.0, 100.0, "V s/rad");
  r.numbers("ka_V_s2_rad", c.ka_V_s2_rad, 0.0, 100.0, "V s^2/rad");
  r.finish();
}

void visit_computed_torque(ConfigReader& r, ComputedTorqueConfig& c) {
  r.numbers("kp_1_s2", c.kp_1_s2, 0.0, 1.0e5, "1/s^2");
  r.numbers("kd_1_s", c.kd_1_s, 0.0, 1.0e3, "1/s");
  r.numbers("ki_1_s3", c.ki_1_s3, 0.0, 1.0e6, "1/s^3");
  r.numbers("integrator_limit_rad_s2", c.integrator_limit_rad_s2, 0.0, 1.0e4, "rad/s^2");
  r.boolean("rotor_inertia", c.rotor_inertia);
  r.number("friction_compensation", c.friction_compensation, 0.0, 1.5);
  r.number("coulomb_smoothing_rad_s", c.coulomb_smoothing_rad_s, 1.0e-4, 1.0, "rad/s");
  r.boolean("inductance_feedforward", c.inductance_feedforward);
  r.boolean("current_loop", c.current_loop);
  r.numbers("current_kp_V_A", c.current_kp_V_A, 0.0, 20.0, "V/A");
  r.numbers("current_ki_V_A_s", c.current_ki_V_A_s, 0.0, 1.0e5, "V/(A s)");
  r.numbers("current_integrator_limit_V", c.current_integrator_limit_V, 0.0, 100.0, "V");
  r.finish();
}

void visit_impedance(ConfigReader& r, ImpedanceConfig& c) {
  r.numbers("stiffness_Nm_rad", c.stiffness_Nm_rad, 0.0, 2000.0, "N m/rad");
  r.numbers("damping_Nm_s_rad", c.damping_Nm_s_rad, 0.0, 200.0, "N m s/rad");
  r.number("guidance_percent", c.guidance_percent, 0.0, 100.0, "%");
  r.number("guidance_rate_percent_s", c.guidance_rate_percent_s, 0.1, 1000.0, "%/s");
  r.boolean("inertia_feedforward", c.inertia_feedforward);
  r.boolean("rotor_inertia", c.rotor_inertia);
  r.boolean("gravity_compensation", c.gravity_compensation);
  r.number("coulomb_compensation", c.coulomb_compensation, 0.0, 1.5);
  r.number("viscous_compensation", c.viscous_compensation, 0.0, 1.0);
  r.number("back_emf_compensation", c.back_emf_compensation, 0.0, 1.0);
  r.number("coulomb_smoothing_rad_s", c.coulomb_smoothing_rad_s, 1.0e-4, 1.0, "rad/s");
  r.finish();
}

}  // namespace

void visit_controller_config(ConfigReader& r, ControllerConfig& c) {
  r.choice("type", c.type, {"pid", "computed-torque", "impedance"});
  r.number("supply_V", c.supply_V, 1.0, 60.0, "V");
  ConfigReader pid = r.child("pid");
  visit_pid(pid, c.pid);
  ConfigReader ct = r.child("computed_torque");
  visit_computed_torque(ct, c.computed_torque);
  ConfigReader imp = r.child("impedance");
  visit_impedance(imp, c.impedance);
  r.finish();
}

}  // namespace llrr::firmware
