// The plant backend in a world (sim/world/world.h): incremental motor encoders, the start
// pose, the joint-side sensors with their fault hooks, the e-stop bits and the truth records.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "hal/plant/plant_hardware.h"
#include "hal/angle_counts.h"

namespace llrr::hal {
namespace {

constexpr TimeNs kMs = 1'000'000;
constexpr double kTwoPi = 2.0 * std::numbers::pi;

// A world without gravity or patient, so a disabled joint stays exactly where it starts.
sim::World still_world() {
  sim::World w;
  w.path = "test-world.yaml";
  w.robot.gravity_m_s2 = {0.0, 0.0};
  w.patient.present = false;
  for (sim::EndStopParams& e : w.end_stops) e.present = false;  // as a world file without end_stops
  w.start.given = true;
  w.start.q_rad = {-0.3, -0.8, 1.5};
  w.encoder_start_counts = {1000, -5, 123456};
  // No end stops: a hand-built world's stop angles default to 0, in contact everywhere else.
  for (auto& e : w.end_stops) e.present = false;
  return w;
}

PlantHardwareConfig config_for(const sim::World& w) {
  PlantHardwareConfig c;
  c.enable_delay_ns = 0;
  c.world = std::make_shared<const sim::World>(w);
  return c;
}

Command all(bool enable, float duty) {
  Command c;
  for (auto& j : c.joints) {
    j.enable = enable;
    j.duty = duty;
  }
  return c;
}

// Counts per joint radian, from the board's encoder geometry and the gear (not the backend's).
double counts_per_rad(const PlantHardwareConfig& c, std::size_t j) {
  return encoder_counts_per_joint_rad(static_cast<double>(c.encoders[j].counts_per_motor_rev), c.robot.drives[j].gear_ratio);
}

// The sensor formula written out independently: zero + dir * round(a * 2^bits / 2pi) mod 2^bits.
int expected_raw(const sim::JointSensorParams& p, double angle_rad) {
  const double n = std::ldexp(1.0, p.bits);
  const double v = p.zero_offset_counts + p.direction * std::round(angle_rad * n / kTwoPi);
  return static_cast<int>(v - n * std::floor(v / n));
}

TEST(PlantWorld, IncrementalCountsStartAtTheConfiguredValueWhereverTheJointIs) {
  for (const std::array<double, 3>& q0 : {std::array<double, 3>{-0.3, -0.8, 1.5}, std::array<double, 3>{0.1, 0.0, 1.0}}) {
    sim::World w = still_world();
    w.start.q_rad = q0;
    PlantHardware hw(config_for(w));
    Feedback fb;
    hw.read(0, fb);
    for (std::size_t j = 0; j < kJointCount; ++j) {
      EXPECT_EQ(fb.joints[j].encoder_counts, w.encoder_start_counts[j]) << kJointNames[j];
      EXPECT_DOUBLE_EQ(hw.plant().state().q_rad[static_cast<Eigen::Index>(j)], q0[j]);
    }
  }
}

TEST(PlantWorld, IncrementalCountsTrackTheMotion) {
  sim::World w = still_world();
  PlantHardwareConfig cfg = config_for(w);
  cfg.encoders[1].direction = -1;  // the board's counting direction still applies
  PlantHardware hw(cfg);
  Feedback fb;
  hw.read(0, fb);
  const sim::Vec3 q0 = hw.plant().state().q_rad;
  for (int k = 0; k < 300; ++k) {
    hw.write(k * kMs, (k + 1) * kMs, all(true, k < 150 ? 0.4f : -0.2f));
    hw.read((k + 1) * kMs, fb);
  }
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const double dq = hw.plant().state().q_rad[static_cast<Eigen::Index>(j)] - q0[static_cast<Eigen::Index>(j)];
    ASSERT_GT(std::fabs(dq), 0.05) << kJointNames[j];
    const double expected = cfg.encoders[j].direction * counts_per_rad(cfg, j) * dq;
    const double got = static_cast<double>(static_cast<std::int32_t>(
        static_cast<std::uint32_t>(fb.joints[j].encoder_counts) - static_cast<std::uint32_t>(w.encoder_start_counts[j])));
    // Each end of the difference is rounded to a whole count.
    EXPECT_NEAR(got, expected, 1.0) << kJointNames[j];
  }
}

TEST(PlantWorld, StartPoseFromTheWorldOrTheOverride) {
  sim::World w = still_world();
  PlantHardwareConfig cfg = config_for(w);
  cfg.initial_q_rad = sim::Vec3(-0.5, -0.5, 1.6);
  EXPECT_EQ(start_pose_rad(cfg), sim::Vec3(-0.3, -0.8, 1.5));
  cfg.start_q_rad = sim::Vec3(-0.2, -1.0, 1.4);
  EXPECT_EQ(start_pose_rad(cfg), sim::Vec3(-0.2, -1.0, 1.4));
  PlantHardware hw(cfg);
  EXPECT_EQ(hw.plant().state().q_rad, sim::Vec3(-0.2, -1.0, 1.4));
  // A world that gives no pose starts at the neutral one.
  w.start.given = false;
  cfg = config_for(w);
  cfg.initial_q_rad = sim::Vec3(-0.5, -0.5, 1.6);
  EXPECT_EQ(start_pose_rad(cfg), cfg.initial_q_rad);
}

TEST(PlantWorld, RandomStartPoseIsReproducibleBySeedAndInsideTheRange) {
  sim::World w = still_world();
  w.start.given = false;  // drawn around the neutral pose (a given pose would be the centre)
  w.start.random = true;
  w.start.range_rad = 0.2;
  PlantHardwareConfig cfg = config_for(w);
  cfg.initial_q_rad = sim::Vec3(-0.5, -0.5, 1.6);
  std::vector<sim::Vec3> poses;
  sim::Vec3 lo = sim::Vec3::Constant(1e9), hi = sim::Vec3::Constant(-1e9);
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    w.start.seed = seed;
    cfg.world = std::make_shared<const sim::World>(w);
    const sim::Vec3 q = start_pose_rad(cfg);
    EXPECT_EQ(start_pose_rad(cfg), q);  // same seed, same pose
    const sim::Vec3 d = q - cfg.initial_q_rad;
    ASSERT_LE(d.cwiseAbs().maxCoeff(), 0.2) << "seed " << seed;
    lo = lo.cwiseMin(d);
    hi = hi.cwiseMax(d);
    poses.push_back(q);
  }
  EXPECT_NE(poses[0], poses[1]);
  // 200 uniform draws cover most of +-0.2 on every joint (a draw stuck at the centre would not).
  EXPECT_LT(lo.maxCoeff(), -0.15);
  EXPECT_GT(hi.minCoeff(), 0.15);
  // The backend starts there, and again after a restart.
  w.start.seed = 7;
  cfg.world = std::make_shared<const sim::World>(w);
  PlantHardware hw(cfg);
  const sim::Vec3 q = hw.plant().state().q_rad;
  EXPECT_EQ(q, start_pose_rad(cfg));
  hw.start();
  EXPECT_EQ(hw.plant().state().q_rad, q);
}

TEST(PlantWorld, JointSensorRawFollowsItsGeometry) {
  sim::World w = still_world();
  w.joint_sensors[0] = {true, 14, 1000, -1, 0.01, 0.0, 0.005};
  w.joint_sensors[1] = {true, 12, 4000, 1, -0.02, 0.0, 0.005};
  w.joint_sensors[2] = {true, 16, 65000, 1, 0.0, 0.0, 0.005};
  PlantHardware hw(config_for(w));
  Feedback fb;
  for (int k = 0; k <= 2; ++k) hw.read(k * kMs, fb);  // each joint sampled once by now
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const double q = w.start.q_rad[j];
    EXPECT_TRUE(fb.joints[j].joint_sensor_ok);
    EXPECT_EQ(fb.joints[j].joint_sensor_raw, expected_raw(w.joint_sensors[j], q + w.joint_sensors[j].offset_error_rad))
        << kJointNames[j];
  }
  // By hand for the hip: 1000 - round(-0.29 * 16384 / 2pi) = 1000 + 756.2.. -> 1756.
  EXPECT_EQ(fb.joints[0].joint_sensor_raw, 1756);
  // The ankle wraps past 2^16: 65000 + round(1.5 * 65536 / 2pi) = 65000 + 15646 - 65536.
  EXPECT_EQ(fb.joints[2].joint_sensor_raw, 65000 + 15646 - 65536);
}

TEST(PlantWorld, JointSensorSamplesEveryPeriodStaggeredByJoint) {
  sim::World w = still_world();
  PlantHardware hw(config_for(w));
  Feedback fb;
  const TimeNs t0 = 7 * kMs;  // the caller's clock need not start at 0
  for (int k = 0; k < 20; ++k) {
    const TimeNs now = t0 + k * kMs;
    hw.read(now, fb);
    for (std::size_t j = 0; j < kJointCount; ++j) {
      const JointFeedback& f = fb.joints[j];
      const bool due = k >= static_cast<int>(j) && (k - static_cast<int>(j)) % 5 == 0;
      EXPECT_EQ(f.joint_sensor_fresh, due) << kJointNames[j] << " at " << k << " ms";
      const int last = k < static_cast<int>(j) ? -1 : k - (k - static_cast<int>(j)) % 5;
      EXPECT_EQ(f.joint_sensor_ok, last >= 0) << kJointNames[j] << " at " << k << " ms";
      if (last >= 0) {
        EXPECT_EQ(f.joint_sensor_time_ns, t0 + last * kMs) << kJointNames[j] << " at " << k << " ms";
      }
      EXPECT_TRUE(f.fresh);  // the motor feedback comes every read
    }
  }
}

TEST(PlantWorld, JointSensorNoiseHasTheConfiguredStatistics) {
  sim::World w = still_world();
  const double sigma_rad = 0.002;  // 5.2 counts of a 14-bit sensor
  for (auto& s : w.joint_sensors) {
    s.noise_rad = sigma_rad;
    s.period_s = 0.001;
  }
  PlantHardware hw(config_for(w));
  const int n = 4000;
  const double per_count = hal::counts_per_rad(joint_sensor_counts_per_rev(14));
  double sum = 0.0, sum2 = 0.0;
  Feedback fb;
  for (int k = 0; k < n + 2; ++k) {
    hw.read(k * kMs, fb);
    if (k < 2) continue;
    const int clean = expected_raw(w.joint_sensors[1], w.start.q_rad[1]);
    const double e = fb.joints[1].joint_sensor_raw - clean;
    sum += e;
    sum2 += e * e;
  }
  ASSERT_EQ(hw.plant().state().q_rad[1], w.start.q_rad[1]);  // the joint never moved
  const double mean = sum / n;
  const double sd = std::sqrt(sum2 / n - mean * mean);
  // Rounding to a count adds a uniform +-0.5 count: variance + 1/12.
  const double expected_sd = std::sqrt(sigma_rad * per_count * sigma_rad * per_count + 1.0 / 12.0);
  // Four standard errors: of the mean sd / sqrt(n), of the standard deviation sd / sqrt(2 n).
  EXPECT_NEAR(mean, 0.0, 4.0 * expected_sd / std::sqrt(n));
  EXPECT_NEAR(sd, expected_sd, 4.0 * expected_sd / std::sqrt(2.0 * n));
  // Seeded: the same world gives the same samples.
  PlantHardware a(config_for(w)), b(config_for(w));
  Feedback fa;
  for (int k = 0; k < 50; ++k) {
    a.read(k * kMs, fa);
    b.read(k * kMs, fb);
    for (std::size_t j = 0; j < kJointCount; ++j) ASSERT_EQ(fa.joints[j].joint_sensor_raw, fb.joints[j].joint_sensor_raw);
  }
}

TEST(PlantWorld, StuckJumpAndBurstHooks) {
  sim::World w = still_world();
  for (auto& s : w.joint_sensors) s.period_s = 0.001;
  PlantHardwareConfig cfg = config_for(w);
  PlantHardware hw(cfg);
  Feedback fb;
  TimeNs t = 0;
  auto step = [&](float duty) {
    hw.write(t, t + kMs, all(true, duty));
    t += kMs;
    hw.read(t, fb);
  };
  hw.read(0, fb);
  step(0.0f);
  step(0.0f);
  step(0.0f);
  // Stuck: the hip moves, its sensor keeps the last raw, fresh and ok.
  const std::uint16_t held = fb.joints[0].joint_sensor_raw;
  hw.joint_sensor_stuck(0);
  for (int k = 0; k < 200; ++k) step(0.8f);
  // (0.05 rad is 130 counts of the sensor)
  ASSERT_GT(std::fabs(hw.plant().state().q_rad[0] - w.start.q_rad[0]), 0.05);
  EXPECT_EQ(fb.joints[0].joint_sensor_raw, held);
  EXPECT_TRUE(fb.joints[0].joint_sensor_fresh);
  EXPECT_TRUE(fb.joints[0].joint_sensor_ok);
  // The knee's sensor kept following its joint.
  EXPECT_EQ(fb.joints[1].joint_sensor_raw, expected_raw(w.joint_sensors[1], hw.plant().state().q_rad[1]));

  // Jump: 10 degrees more on the ankle's angle, from the next sample on; twice adds up.
  EXPECT_EQ(fb.joints[2].joint_sensor_raw, expected_raw(w.joint_sensors[2], hw.plant().state().q_rad[2]));
  hw.joint_sensor_jump(2, 10.0 * std::numbers::pi / 180.0);
  hw.joint_sensor_jump(2, 5.0 * std::numbers::pi / 180.0);
  t += kMs;
  hw.read(t, fb);
  EXPECT_EQ(fb.joints[2].joint_sensor_raw,
            expected_raw(w.joint_sensors[2], hw.plant().state().q_rad[2] + 15.0 * std::numbers::pi / 180.0));

  // Burst: noise of 1 degree on the knee for 50 ms of plant time, then clean again.
  hw.joint_sensor_noise_burst(1, std::numbers::pi / 180.0, 0.05);
  auto knee_error = [&] {
    t += kMs;
    hw.read(t, fb);
    return fb.joints[1].joint_sensor_raw - expected_raw(w.joint_sensors[1], hw.plant().state().q_rad[1]);
  };
  double sum2 = 0.0;
  const int n = 40;
  for (int k = 0; k < n; ++k) {
    const double e = knee_error();
    sum2 += e * e;
  }
  // 1 degree is 45.5 counts; over 40 samples the rms lies well within 45.5 * (1 +- 0.5).
  EXPECT_NEAR(std::sqrt(sum2 / n), 45.5, 22.0);
  for (int k = 0; k < 10; ++k) (void)knee_error();
  for (int k = 0; k < 20; ++k) EXPECT_EQ(knee_error(), 0) << k;
  // start() clears the hooks.
  hw.start();
  hw.read(0, fb);
  EXPECT_EQ(fb.joints[0].joint_sensor_raw, expected_raw(w.joint_sensors[0], w.start.q_rad[0]));
}

TEST(PlantWorld, WithoutAWorldThereIsNoJointSensorAndCountsAreAbsolute) {
  PlantHardwareConfig cfg;
  cfg.initial_q_rad = sim::Vec3(0.2, -0.4, 1.2);
  PlantHardware hw(cfg);
  Feedback fb;
  hw.read(0, fb);
  EXPECT_EQ(fb.joints[1].encoder_counts, std::lround(-0.4 * counts_per_rad(cfg, 1)));
  for (int k = 0; k < 10; ++k) {
    hw.read(k * kMs, fb);
    for (std::size_t j = 0; j < kJointCount; ++j) {
      EXPECT_FALSE(fb.joints[j].joint_sensor_ok);
      EXPECT_FALSE(fb.joints[j].joint_sensor_fresh);
    }
  }
  // A world's sensor marked absent reports nothing either.
  sim::World w = still_world();
  w.joint_sensors[2].present = false;
  PlantHardware hw2(config_for(w));
  for (int k = 0; k < 10; ++k) hw2.read(k * kMs, fb);
  EXPECT_TRUE(fb.joints[1].joint_sensor_ok);
  EXPECT_FALSE(fb.joints[2].joint_sensor_ok);
}

TEST(PlantWorld, TruthRecordsTheRangeOfEveryJoint) {
  sim::World w = still_world();
  PlantHardware hw(config_for(w));
  Feedback fb;
  hw.read(0, fb);
  double lo = w.start.q_rad[0], hi = lo;
  for (int k = 0; k < 400; ++k) {
    hw.write(k * kMs, (k + 1) * kMs, all(true, k < 200 ? 0.4f : -0.4f));
    hw.read((k + 1) * kMs, fb);
    lo = std::min(lo, hw.plant().state().q_rad[0]);
    hi = std::max(hi, hw.plant().state().q_rad[0]);
  }
  // Sampled every ms here, every plant step there: the backend's range contains ours.
  EXPECT_LE(hw.min_q_rad()[0], lo);
  EXPECT_GE(hw.max_q_rad()[0], hi);
  EXPECT_NEAR(hw.min_q_rad()[0], lo, 1e-3);
  EXPECT_NEAR(hw.max_q_rad()[0], hi, 1e-3);
  EXPECT_GT(hi - lo, 0.1);
  hw.start();
  EXPECT_EQ(hw.min_q_rad(), hw.plant().state().q_rad);
  EXPECT_EQ(hw.max_q_rad(), hw.plant().state().q_rad);
}

TEST(PlantWorld, ThePatientsLegMakesThePlantHeavier) {
  sim::World w = still_world();
  PlantHardware bare(config_for(w));
  w.patient.present = true;
  PlantHardware with_leg(config_for(w));
  for (std::size_t j = 0; j < kJointCount; ++j) {
    EXPECT_GT(with_leg.plant().params().links[j].mass_kg, bare.plant().params().links[j].mass_kg + 0.5) << kJointNames[j];
  }
  EXPECT_EQ(bare.plant().params().links[0].mass_kg, w.robot.links[0].mass_kg);
}

TEST(PlantWorld, RefusesAJointSensorTheHalCannotCarry) {
  sim::World w = still_world();
  w.joint_sensors[1].bits = 17;
  EXPECT_THROW(
      {
        try {
          PlantHardware hw(config_for(w));
        } catch (const std::invalid_argument& e) {
          EXPECT_NE(std::string(e.what()).find("test-world.yaml: joint sensor of the knee has 17 bits"),
                    std::string::npos)
              << e.what();
          throw;
        }
      },
      std::invalid_argument);
  w.joint_sensors[1].bits = 14;
  w.joint_sensors[0].period_s = 0.0;
  EXPECT_THROW(PlantHardware hw(config_for(w)), std::invalid_argument);
}

}  // namespace
}  // namespace llrr::hal
