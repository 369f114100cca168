// The one counts-per-radian definition (hal/angle_counts.h) against values computed here
// independently, and the conversions built on it agreeing with each other: the plant's
// encoder, and the supervisor's geometry see the same scale.
#include <gtest/gtest.h>

#include <cmath>

#include "firmware/app/robot_backend.h"
#include "firmware/config/board_config.h"
#include "hal/angle_counts.h"
#include "hal/plant/plant_sensors.h"

namespace llrr::hal {
namespace {

// 2 pi to more digits than a double holds, so the expectation is not the function's own constant.
constexpr long double kTwoPiL = 6.283185307179586476925286766559L;

TEST(AngleCounts, CountsPerRadianAreCountsPerRevolutionOverTwoPi) {
  for (const double cpr : {4096.0, 16384.0, 2000.0, 1.0}) {
    EXPECT_NEAR(counts_per_rad(cpr), static_cast<double>(static_cast<long double>(cpr) / kTwoPiL), 1e-15 * cpr) << cpr;
    EXPECT_NEAR(rad_per_count(cpr) * counts_per_rad(cpr), 1.0, 1e-15) << cpr;
  }
  // The robot's drive train: 4096 counts per motor revolution (x4 quadrature), 19:1 gear.
  EXPECT_NEAR(encoder_counts_per_joint_rad(4096.0, 19.0), static_cast<double>(77824.0L / kTwoPiL), 1e-9);
  EXPECT_NEAR(encoder_rad_per_count(4096.0, 19.0), static_cast<double>(kTwoPiL / 77824.0L), 1e-18);
  EXPECT_EQ(joint_sensor_counts_per_rev(14), 16384.0);
  EXPECT_EQ(joint_sensor_counts_per_rev(1), 2.0);
  static_assert(encoder_counts_per_joint_rev(4096.0, 19.0) == 77824.0, "usable in constant expressions");
}

TEST(AngleCounts, ThePlantEncoderAndTheSupervisorAgree) {
  const firmware::BoardConfig board = firmware::load_board_config(LLRR_SOURCE_DIR "/boards/sim/board.yaml");
  const firmware::JointGeometry g = firmware::joint_geometry(board);
  for (std::size_t j = 0; j < kJointCount; ++j) {
    plant::EncoderModel e;
    e.counts_per_motor_rev = board.encoders.counts_per_motor_rev;
    e.gear_ratio = board.robot.drives[j].gear_ratio;
    // One joint radian on the plant's encoder is the supervisor's counts per radian, to the count.
    const double per_rad = encoder_counts_per_joint_rad(static_cast<double>(e.counts_per_motor_rev), e.gear_ratio);
    EXPECT_DOUBLE_EQ(g.counts_per_joint_rad[j], per_rad);
    EXPECT_EQ(plant::encoder_counts(e, 1.0), static_cast<std::int32_t>(std::lround(per_rad)));
    // A whole joint revolution is exactly counts per motor revolution times the gear ratio.
    EXPECT_EQ(plant::encoder_counts(e, static_cast<double>(kTwoPiL)),
              static_cast<std::int32_t>(std::lround(static_cast<double>(e.counts_per_motor_rev) * e.gear_ratio)));
    // And back: the counts read as the angle that made them, to one count.
    EXPECT_NEAR(plant::encoder_angle_rad(e, plant::encoder_counts(e, 0.7)), 0.7, encoder_rad_per_count(4096.0, 19.0));
  }
}

}  // namespace
}  // namespace llrr::hal
