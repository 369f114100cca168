// JointEstimator: counts -> angle (exact), int32 wraparound, velocity of a quantised ramp
// (bound derived from the observer's impulse response), sinusoid lag against the observer's
// frequency response computed from an independent state-space form, torque = Kg Km i.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <cstdint>
#include <limits>
#include <numbers>

#include "firmware/estimation/joint_estimator.h"

namespace llrr::firmware {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDt = 1e-3;
constexpr double kCountsPerJointRev = 4096.0 * 19.0;
constexpr double kDelta = 2.0 * kPi / kCountsPerJointRev;  // one count at the joint, rad

hal::Feedback feedback_of(const std::array<std::int32_t, 3>& counts, bool fresh = true) {
  hal::Feedback fb;
  for (std::size_t j = 0; j < 3; ++j) {
    fb.joints[j].encoder_counts = counts[j];
    fb.joints[j].fresh = fresh;
  }
  return fb;
}

// Raw counts of an ideal encoder (truncating, as a quadrature counter does) at joint angle q.
std::int32_t encoder_counts(double q_rad) {
  const auto c = static_cast<std::int64_t>(std::floor(q_rad / kDelta));
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(static_cast<std::uint64_t>(c)));
}

// The observer as a linear system x = (q_hat, w_hat) driven by the measurement z, written
// from its equations (predict q += w dt; e = z - q; q += kp dt e; w += ki dt e):
//   x+ = A x + B z,  w_hat = C x.
struct ObserverSs {
  Eigen::Matrix2d A;
  Eigen::Vector2d B;
  Eigen::RowVector2d C;
};
ObserverSs observer_ss(double wn, double zeta, double dt) {
  const double a = 2.0 * zeta * wn * dt, b = wn * wn * dt;
  ObserverSs s;
  // q+ = (1 - a)(q + w dt) + a z;  w+ = w - b (q + w dt) + b z
  s.A << 1.0 - a, (1.0 - a) * dt, -b, 1.0 - b * dt;
  s.B << a, b;
  s.C << 0.0, 1.0;
  return s;
}

// sum |h_k| of the observer's velocity impulse response in closed form, from its
// characteristic polynomial (not by iterating the matrices): with a = 2 zeta wn dt and
// c = wn^2 dt^2, z^2 - (2 - a - c) z + (1 - a) has real roots l1 > l2 for zeta = 1 (the
// discriminant is 4 x^3 + x^4 > 0, x = wn dt), so h_k = p l1^k + r l2^k with h_0 = wn^2 dt,
// h_1 = h_0 (1 - a - c). Type 2: sum h_k = H(1) = 0, and h changes sign once (at K), so
// sum |h_k| = 2 sum_{k<K} h_k, two finite geometric sums. As dt -> 0 this tends to the
// continuous value: h(t) = wn^2 (1 - wn t) e^(-wn t), whose L1 norm is 2 wn / e.
double observer_l1_closed_form(double wn, double zeta, double dt) {
  const double a = 2.0 * zeta * wn * dt, c = wn * wn * dt * dt;
  const double tr = 2.0 - a - c, det = 1.0 - a, disc = tr * tr - 4.0 * det;
  EXPECT_GT(disc, 0.0) << "closed form written for real roots (zeta >= 1)";
  const double l1 = 0.5 * (tr + std::sqrt(disc)), l2 = 0.5 * (tr - std::sqrt(disc));
  const double h0 = wn * wn * dt, h1 = h0 * (1.0 - a - c);
  const double p = (h1 - h0 * l2) / (l1 - l2), r = h0 - p;
  EXPECT_LT(p, 0.0);
  // p and r grow as the roots close in (small dt): judge the sum against its terms' size.
  const double sum_p = p / (1.0 - l1), sum_r = r / (1.0 - l2);
  EXPECT_NEAR(sum_p + sum_r, 0.0, 1e-12 * (std::fabs(sum_p) + std::fabs(sum_r))) << "H(1) = 0";
  // h_k < 0 from K on: p l1^k + r l2^k < 0  <=>  (l1 / l2)^k > -r / p.
  const double K = std::floor(std::log(-r / p) / std::log(l1 / l2)) + 1.0;
  return 2.0 * (p * (1.0 - std::pow(l1, K)) / (1.0 - l1) + r * (1.0 - std::pow(l2, K)) / (1.0 - l2));
}

TEST(JointEstimator, ObserverL1ClosedFormTendsToTheContinuousValue) {
  const double wn = 2.0 * kPi * 50.0;
  for (double dt : {1e-6, 1e-7}) {
    // The discrete sum differs from the integral by O(wn dt).
    EXPECT_NEAR(observer_l1_closed_form(wn, 1.0, dt) / (2.0 * wn / std::numbers::e), 1.0, 2.0 * wn * dt) << dt;
  }
}

TEST(JointEstimator, AngleConversionIsExact) {
  EstimatorConfig cfg;
  cfg.zero_offset_counts = {1000, -5000, 0};
  cfg.direction = {1, -1, 1};
  JointEstimator est(cfg);
  // Quarter joint turns are whole numbers of counts: 4096 * 19 / 4 = 19456.
  const std::int32_t quarter = 19456;
  est.reset(feedback_of({1000, -5000, 0}));
  JointState s = est.update(feedback_of({1000 + quarter, -5000 + 2 * quarter, -quarter}), kDt);
  EXPECT_DOUBLE_EQ(s.q_rad[0], kPi / 2.0);
  EXPECT_DOUBLE_EQ(s.q_rad[1], -kPi);  // reversed joint
  EXPECT_DOUBLE_EQ(s.q_rad[2], -kPi / 2.0);
  // One count is 2 pi / (4096 * 19) at the joint.
  s = est.update(feedback_of({1001, -5000, 1}), kDt);
  EXPECT_DOUBLE_EQ(s.q_rad[0], kDelta);
  EXPECT_DOUBLE_EQ(s.q_rad[1], 0.0);
  EXPECT_DOUBLE_EQ(s.q_rad[2], kDelta);
  EXPECT_DOUBLE_EQ(est.rad_per_count(1), -kDelta);
  for (std::size_t j = 0; j < 3; ++j) EXPECT_FALSE(s.predicted[j]);
}

TEST(JointEstimator, CountsForAngleInvertsTheConversion) {
  EstimatorConfig cfg;
  cfg.zero_offset_counts = {std::numeric_limits<std::int32_t>::max() - 10, 7, -3};
  cfg.direction = {1, -1, 1};
  JointEstimator est(cfg);
  const Vec3 q(0.7, -1.3, 0.25);
  est.reset(feedback_of({est.counts_for_angle(0, q[0]), est.counts_for_angle(1, q[1]), est.counts_for_angle(2, q[2])}));
  const JointState s = est.update(
      feedback_of({est.counts_for_angle(0, q[0]), est.counts_for_angle(1, q[1]), est.counts_for_angle(2, q[2])}),
      kDt);
  for (int j = 0; j < 3; ++j) EXPECT_NEAR(s.q_rad[j], q[j], 0.5 * kDelta + 1e-15);
}

TEST(JointEstimator, UnwrapsInt32Wraparound) {
  EstimatorConfig cfg;
  // The zero sits just below the wrap point, so both the offset and the motion cross it.
  cfg.zero_offset_counts = {std::numeric_limits<std::int32_t>::max() - 100, 0, std::numeric_limits<std::int32_t>::min() + 5};
  JointEstimator est(cfg);
  std::array<std::int64_t, 3> truth{-50, 0, -20};  // counts from zero, int64 ground truth
  auto raw = [&](std::size_t j) {
    const std::int64_t c = truth[j] + cfg.zero_offset_counts[j];
    return static_cast<std::int32_t>(static_cast<std::uint32_t>(static_cast<std::uint64_t>(c)));
  };
  est.reset(feedback_of({raw(0), raw(1), raw(2)}));
  // Hip runs forward, ankle backward, each through the int32 wrap; the knee makes big steps
  // (30 000 counts per sample, 1.4 rad/ms: far above reality, well below 2^31).
  const std::array<std::int64_t, 3> step{37, 30000, -41};
  for (int k = 0; k < 20000; ++k) {
    for (std::size_t j = 0; j < 3; ++j) truth[j] += step[j];
    const JointState s = est.update(feedback_of({raw(0), raw(1), raw(2)}), kDt);
    for (std::size_t j = 0; j < 3; ++j) {
      ASSERT_DOUBLE_EQ(s.q_rad[static_cast<int>(j)], static_cast<double>(truth[j]) * kDelta) << "joint " << j << " k " << k;
    }
  }
  // The hip went from below to above the wrap point of its raw counts.
  EXPECT_GT(truth[0] + cfg.zero_offset_counts[0], std::numeric_limits<std::int32_t>::max());
}

TEST(JointEstimator, RampVelocityConvergesWithinQuantisationBound) {
  EstimatorConfig cfg;
  JointEstimator est(cfg);
  const double wn = 2.0 * kPi * cfg.velocity_bandwidth_Hz;
  // Bound: the truncation error n in (-delta, 0] is a constant -delta/2 (no effect on the
  // velocity: the loop is type 2) plus a ripple |w| <= delta/2, which reaches w_hat through
  // the observer's impulse response h: |w_hat - v| <= delta/2 * sum |h_k| once transients have
  // died. sum |h_k| from the independent state-space form; continuous-time value 2 wn / e.
  const ObserverSs ss = observer_ss(wn, cfg.velocity_damping, kDt);
  double l1 = 0.0;
  Eigen::Vector2d x = ss.B;  // response to a unit impulse at k = 0
  for (int k = 0; k < 20000; ++k) {
    l1 += std::abs(ss.C * x);
    x = ss.A * x;
  }
  const double bound = 0.5 * kDelta * l1;
  // Derivation check: the iterated sum against the closed form (20000 terms leave a tail
  // below l1^20000, nothing at double precision).
  ASSERT_DOUBLE_EQ(cfg.velocity_damping, 1.0);
  const double l1_closed = observer_l1_closed_form(wn, cfg.velocity_damping, kDt);
  EXPECT_NEAR(l1, l1_closed, 1e-12 * l1_closed) << "derivation check";
  RecordProperty("observer_l1_over_continuous", std::to_string(l1 / (2.0 * wn / std::numbers::e)));

  for (double v : {0.05, 0.3, -1.0, 2.5}) {
    est.reset(feedback_of({0, 0, 0}));
    double max_err = 0.0, sum = 0.0;
    int n = 0;
    for (int k = 1; k <= 3000; ++k) {
      const std::int32_t c = encoder_counts(v * k * kDt);
      const JointState s = est.update(feedback_of({c, c, c}), kDt);
      if (k > 500) {  // the start transient from w_hat = 0 decays as (1 + wn t) e^(-wn t)
        max_err = std::max(max_err, std::abs(s.qd_rad_s[1] - v));
        sum += s.qd_rad_s[1];
        ++n;
      }
    }
    EXPECT_LE(max_err, bound) << "v = " << v;
    EXPECT_NEAR(sum / n, v, 0.05 * bound) << "mean velocity, v = " << v;
    RecordProperty("ramp_max_error_rad_s_v" + std::to_string(static_cast<int>(v * 100)), std::to_string(max_err));
  }
  RecordProperty("quantisation_bound_rad_s", std::to_string(bound));
}

TEST(JointEstimator, SinusoidLagMatchesObserverFrequencyResponse) {
  EstimatorConfig cfg;
  JointEstimator est(cfg);
  const double wn = 2.0 * kPi * cfg.velocity_bandwidth_Hz;
  const ObserverSs ss = observer_ss(wn, cfg.velocity_damping, kDt);
  for (double f : {0.5, 2.0, 5.0}) {
    const double w = 2.0 * kPi * f, amp = 0.5;
    // Independent expectation: discrete frequency response from position to w_hat, divided by
    // the true velocity's (j w), gives gain and phase relative to qd.
    const std::complex<double> z = std::polar(1.0, w * kDt);
    const Eigen::Matrix2cd zi = z * Eigen::Matrix2cd::Identity() - ss.A.cast<std::complex<double>>();
    const std::complex<double> h =
        (ss.C.cast<std::complex<double>>() * zi.inverse() * (z * ss.B.cast<std::complex<double>>()))(0);
    const std::complex<double> rel = h / std::complex<double>(0.0, w);
    const double lag_expected = -std::arg(rel);

    est.reset(feedback_of({0, 0, 0}));
    // Least-squares fit of qd_hat = a sin + b cos over whole periods after settling.
    double ss_ = 0, sc = 0, cc = 0, ys = 0, yc = 0;
    const int n_settle = 1000, n_fit = static_cast<int>(std::lround(4.0 / f / kDt));
    for (int k = 1; k <= n_settle + n_fit; ++k) {
      const double t = k * kDt;
      const std::int32_t c = encoder_counts(amp * std::sin(w * t));
      const JointState s = est.update(feedback_of({c, c, c}), kDt);
      if (k > n_settle) {
        const double sn = std::sin(w * t), cs = std::cos(w * t), y = s.qd_rad_s[0];
        ss_ += sn * sn, sc += sn * cs, cc += cs * cs, ys += y * sn, yc += y * cs;
      }
    }
    const double det = ss_ * cc - sc * sc;
    const double a = (ys * cc - yc * sc) / det, b = (yc * ss_ - ys * sc) / det;
    // qd = amp w cos; qd_hat = g amp w cos(wt - lag) = g amp w (cos lag cos + sin lag sin)
    const double gain = std::hypot(a, b) / (amp * w);
    const double lag = std::atan2(a, b);
    EXPECT_NEAR(lag, lag_expected, 2e-3) << "f = " << f;
    EXPECT_NEAR(gain, std::abs(rel), 2e-3) << "f = " << f;
    // The documented bound: a delay of at most 2 zeta / wn + one period.
    EXPECT_LE(lag / w, 2.0 * cfg.velocity_damping / wn + kDt) << "f = " << f;
    RecordProperty("lag_ms_at_" + std::to_string(static_cast<int>(f * 10)) + "dHz", std::to_string(1e3 * lag / w));
  }
}

TEST(JointEstimator, MissingSamplesArePredictedAndFlagged) {
  JointEstimator est;
  const double v = 0.8;
  est.reset(feedback_of({0, 0, 0}));
  int k = 0;
  for (; k < 1000; ++k) {
    const std::int32_t c = encoder_counts(v * (k + 1) * kDt);
    est.update(feedback_of({c, c, c}), kDt);
  }
  // The knee misses five samples; hip and ankle keep coming.
  for (int m = 1; m <= 5; ++m, ++k) {
    const std::int32_t c = encoder_counts(v * (k + 1) * kDt);
    hal::Feedback fb = feedback_of({c, 12345678, c});
    fb.joints[1].fresh = false;  // a stale, wrong value that must not be used
    const JointState s = est.update(fb, kDt);
    EXPECT_TRUE(s.predicted[1]);
    EXPECT_FALSE(s.predicted[0]);
    EXPECT_EQ(est.missed_samples(1), static_cast<std::uint32_t>(m));
    EXPECT_NEAR(s.q_rad[1], v * (k + 1) * kDt, 3.0 * kDelta);
    EXPECT_NEAR(s.qd_rad_s[1], v, 0.02);
  }
  const std::int32_t c = encoder_counts(v * (k + 1) * kDt);
  const JointState s = est.update(feedback_of({c, c, c}), kDt);
  EXPECT_FALSE(s.predicted[1]);
  EXPECT_EQ(est.missed_samples(1), 0u);
  EXPECT_NEAR(s.q_rad[1], s.q_rad[0], 1e-15);
}

TEST(JointEstimator, TorqueIsGearTimesTorqueConstantTimesCurrent) {
  EstimatorConfig cfg;
  cfg.direction = {1, -1, 1};
  cfg.torque_constant_Nm_A = {0.08, 0.08, 0.05};
  cfg.gear_ratio = {19.0, 19.0, 10.0};
  JointEstimator est(cfg);
  hal::Feedback fb = feedback_of({0, 0, 0});
  fb.joints[0].current_A = 1.5f;
  fb.joints[1].current_A = 2.0f;
  fb.joints[2].current_A = -4.0f;
  est.reset(fb);
  const JointState s = est.update(fb, kDt);
  EXPECT_DOUBLE_EQ(s.torque_Nm[0], 19.0 * 0.08 * 1.5);
  EXPECT_DOUBLE_EQ(s.torque_Nm[1], -19.0 * 0.08 * 2.0);  // reversed: motor torque opposes +q
  EXPECT_DOUBLE_EQ(s.torque_Nm[2], 10.0 * 0.05 * -4.0);
  EXPECT_DOUBLE_EQ(s.current_A[1], -2.0);
  // A stale sample keeps the last current.
  fb.joints[0].current_A = 9.0f;
  fb.joints[0].fresh = false;
  EXPECT_DOUBLE_EQ(est.update(fb, kDt).torque_Nm[0], 19.0 * 0.08 * 1.5);
}

}  // namespace
}  // namespace llrr::firmware
