#include "sim/params/robot_params_yaml.h"

#include <array>
#include <limits>
#include <sstream>

namespace llrr::sim {
namespace {

constexpr std::array<const char*, kJointCount> kJointKeys{"hip", "knee", "ankle"};
constexpr double kHuge = std::numeric_limits<double>::max();

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

// A strictly positive number in (0, max]; ConfigReader's ranges are closed, so the lower
// bound is checked here to give an honest "(0, max]" in the message.
void positive(yaml::ConfigReader& r, const char* key, double& value, double max, const char* unit) {
  if (!r.has(key)) {
    r.number(key, value, 0.0, max, unit);  // marks the key visited; keeps the default
    return;
  }
  double v = value;
  r.number(key, v, -kHuge, kHuge, unit);
  if (!(v > 0.0) || v > max) {
    r.fail(key, r.node()[key].Scalar(), "out of range, allowed (0, " + fmt(max) + "] " + unit);
  }
  value = v;
}

void visit_link(yaml::ConfigReader r, LinkParams& link) {
  positive(r, "mass_kg", link.mass_kg, 500.0, "kg");
  positive(r, "length_m", link.length_m, 5.0, "m");
  r.number("com_m", link.com_m, 0.0, 5.0, "m");
  if (link.com_m > link.length_m) {
    r.fail("com_m", fmt(link.com_m), "out of range, allowed [0, length_m = " + fmt(link.length_m) + "] m");
  }
  // Optional: without it the link is a slender rod (m l^2 / 12 about its COM).
  if (r.has("inertia_com_kg_m2")) positive(r, "inertia_com_kg_m2", link.inertia_com_kg_m2, 100.0, "kg m^2");
  r.finish();
}

void visit_drive(yaml::ConfigReader r, DriveParams& d) {
  r.number("static_friction_Nm", d.static_friction_Nm, 0.0, 100.0, "N m");
  r.number("coulomb_friction_Nm", d.coulomb_friction_Nm, 0.0, 100.0, "N m");
  r.number("viscous_friction_Nm_s", d.viscous_friction_Nm_s, 0.0, 100.0, "N m s/rad");
  positive(r, "torque_constant_Nm_A", d.torque_constant_Nm_A, 100.0, "N m/A");
  positive(r, "back_emf_V_s", d.back_emf_V_s, 100.0, "V s/rad");
  positive(r, "inductance_H", d.inductance_H, 10.0, "H");
  positive(r, "resistance_Ohm", d.resistance_Ohm, 1000.0, "Ohm");
  positive(r, "rotor_inertia_kg_m2", d.rotor_inertia_kg_m2, 1.0, "kg m^2");
  positive(r, "gear_ratio", d.gear_ratio, 10000.0, "");
  // Karnopp: breakaway needs at least the sliding level, or a joint would stick while the
  // torque on it exceeds the friction it feels when sliding.
  if (d.static_friction_Nm < d.coulomb_friction_Nm) {
    r.fail("static_friction_Nm", fmt(d.static_friction_Nm),
           "out of range, allowed [coulomb_friction_Nm = " + fmt(d.coulomb_friction_Nm) + ", 100] N m");
  }
  r.finish();
}

}  // namespace

void visit_robot_params(yaml::ConfigReader& r, RobotParams& params) {
  {
    yaml::ConfigReader links = r.child("links");
    for (std::size_t j = 0; j < kJointCount; ++j) visit_link(links.child(kJointKeys[j]), params.links[j]);
    links.finish();
  }
  {
    yaml::ConfigReader drives = r.child("drives");
    // `defaults` (Table 2 values where it is silent) applies to all three drives first; a
    // joint's own section then overrides single values.
    const bool has_defaults = drives.has("defaults");
    DriveParams defaults{};
    visit_drive(drives.child("defaults"), defaults);
    for (std::size_t j = 0; j < kJointCount; ++j) {
      if (has_defaults) params.drives[j] = defaults;
      visit_drive(drives.child(kJointKeys[j]), params.drives[j]);
    }
    drives.finish();
  }
  r.numbers("gravity_m_s2", params.gravity_m_s2, -100.0, 100.0, "m/s^2");
  positive(r, "stiction_velocity_band_rad_s", params.stiction_velocity_band_rad_s, 10.0, "rad/s");
}

RobotParams load_robot_params(const std::string& path) {
  yaml::ConfigReader r = yaml::ConfigReader::load_file(path);
  RobotParams p;
  visit_robot_params(r, p);
  r.finish();
  return p;
}

}  // namespace llrr::sim
