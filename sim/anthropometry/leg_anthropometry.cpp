#include "sim/anthropometry/leg_anthropometry.h"

namespace llrr::sim {
namespace {

// de Leva 1996, Table 4 (relative to stature: segment length / 1.735 m female, / 1.741 m
// male reference subjects; mass %, COM % from the proximal end, sagittal r_g %).
constexpr std::array<SegmentFractions, kJointCount> kFemale{{
    {0.1478, 0.3685 / 1.735, 0.3612, 0.369},  // thigh, hip joint centre - knee joint centre
    {0.0481, 0.4323 / 1.735, 0.4416, 0.271},  // shank, knee joint centre - lateral malleolus
    {0.0129, 0.2283 / 1.735, 0.4014, 0.299},  // foot, heel - toe tip
}};
constexpr std::array<SegmentFractions, kJointCount> kMale{{
    {0.1416, 0.4222 / 1.741, 0.4095, 0.329},
    {0.0433, 0.4340 / 1.741, 0.4459, 0.255},
    {0.0137, 0.2581 / 1.741, 0.4415, 0.257},
}};

}  // namespace

const std::array<SegmentFractions, kJointCount>& de_leva_fractions(Sex sex) noexcept {
  return sex == Sex::kFemale ? kFemale : kMale;
}

LegSegments leg_segments(double height_m, double mass_kg, Sex sex) noexcept {
  LegSegments leg{};
  const auto& f = de_leva_fractions(sex);
  for (std::size_t j = 0; j < kJointCount; ++j) {
    SegmentParams& s = leg[j];
    s.mass_kg = f[j].mass * mass_kg;
    s.length_m = f[j].length * height_m;
    s.com_m = f[j].com * s.length_m;
    const double rg = f[j].radius_of_gyration * s.length_m;
    s.inertia_com_kg_m2 = s.mass_kg * rg * rg;
  }
  return leg;
}

RobotParams with_leg(const RobotParams& robot, const LegSegments& leg, double scale) noexcept {
  RobotParams out = robot;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const LinkParams& r = robot.links[j];
    const double mr = r.mass_kg, ml = scale * leg[j].mass_kg;
    const double m = mr + ml;
    if (!(ml > 0.0) || !(m > 0.0)) continue;
    const double com = (mr * r.com_m + ml * leg[j].com_m) / m;
    const double dr = r.com_m - com, dl = leg[j].com_m - com;
    LinkParams& o = out.links[j];
    o.mass_kg = m;
    o.com_m = com;
    o.inertia_com_kg_m2 = link_inertia_com_kg_m2(r) + mr * dr * dr + scale * leg[j].inertia_com_kg_m2 + ml * dl * dl;
  }
  return out;
}

}  // namespace llrr::sim
