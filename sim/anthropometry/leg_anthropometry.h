#pragma once
// The patient's leg from a body-segment table: segment masses, lengths, COM positions and
// inertias of thigh, shank and foot, scaled by stature and body mass, and the robot's links
// with that leg strapped to them. The one place both the simulated world (the true patient)
// and the firmware (the patient profile) compute a leg, so they differ only by their inputs.
//
// Table: de Leva (1996), "Adjustments to Zatsiorsky-Seluyanov's segment inertia parameters",
// J. Biomech. 29(9), Table 4 (female / male), sagittal radii of gyration. Per segment:
// m = f_m M, L = f_L H, COM at f_c L from the proximal joint, I_cm = m (f_rg L)^2.
#include <array>

#include "sim/params/robot_params.h"

namespace llrr::sim {

enum class Sex { kFemale, kMale };

struct SegmentParams {
  double mass_kg = 0.0;
  double length_m = 0.0;
  double com_m = 0.0;              // from the proximal joint, along the segment
  double inertia_com_kg_m2 = 0.0;  // about the COM, normal to the sagittal plane
};

// Thigh (hip joint - knee joint), shank (knee - ankle), foot: joint order hip, knee, ankle.
using LegSegments = std::array<SegmentParams, kJointCount>;

struct SegmentFractions {
  double mass = 0.0;    // of body mass
  double length = 0.0;  // of stature
  double com = 0.0;     // of segment length, from the proximal end
  double radius_of_gyration = 0.0;  // sagittal, about the COM, of segment length
};

// de Leva's fractions for one sex (thigh, shank, foot).
const std::array<SegmentFractions, kJointCount>& de_leva_fractions(Sex sex) noexcept;

// One leg of a person of stature height_m and body mass mass_kg. The foot's COM is placed
// along the robot's foot link from the ankle (the planar model has no heel offset).
LegSegments leg_segments(double height_m, double mass_kg, Sex sex) noexcept;

// The robot's links with the leg attached: masses add, the COM is the combined one on the
// link axis, the inertia is about the combined COM (parallel-axis theorem). The robot's
// link lengths (joint to joint) stay: the robot is adjusted to the patient's joints.
// `scale` multiplies the leg's masses and inertias (1 = as tabulated).
RobotParams with_leg(const RobotParams& robot, const LegSegments& leg, double scale = 1.0) noexcept;

}  // namespace llrr::sim
