// The polled drive-enable sequence on its own.
#include <gtest/gtest.h>

#include "firmware/safety/drive_enable.h"

namespace llrr::firmware {
namespace {

using Phase = DriveEnableSequencer::Phase;

hal::Feedback with_status(std::uint16_t a, std::uint16_t b, std::uint16_t c) {
  hal::Feedback fb;
  fb.joints[0].status = a;
  fb.joints[1].status = b;
  fb.joints[2].status = c;
  return fb;
}

constexpr std::uint16_t kOn = hal::status::kReady | hal::status::kEnabled;
constexpr std::uint16_t kOff = hal::status::kReady;

TEST(DriveEnable, EnablesWhenEveryDriveReportsEnabledWithoutFault) {
  DriveEnableSequencer s;
  s.set_timeout(10);
  EXPECT_FALSE(s.poll(0, nullptr).enable);
  s.request_enable();
  hal::Feedback fb = with_status(kOn, kOff, kOn);
  DriveEnableSequencer::Poll p = s.poll(100, &fb);
  EXPECT_TRUE(p.enable);
  EXPECT_FALSE(p.became_enabled);
  fb = with_status(kOn, kOn | hal::status::kFault, kOn);
  EXPECT_FALSE(s.poll(101, &fb).became_enabled) << "enabled with a fault is not enabled";
  fb = with_status(kOn, kOn, kOn);
  p = s.poll(102, &fb);
  EXPECT_TRUE(p.became_enabled);
  EXPECT_EQ(s.phase(), Phase::kEnabled);
  EXPECT_FALSE(s.poll(103, &fb).became_enabled) << "reported once";
}

TEST(DriveEnable, TimesOutNamingTheDriveThatDidNotFollow) {
  DriveEnableSequencer s;
  s.set_timeout(10);
  s.request_enable();
  const hal::Feedback fb = with_status(kOn, kOn, kOff);
  EXPECT_FALSE(s.poll(100, &fb).timed_out);  // timer starts here
  EXPECT_FALSE(s.poll(110, &fb).timed_out);  // exactly the timeout: not yet
  const DriveEnableSequencer::Poll p = s.poll(111, &fb);
  EXPECT_TRUE(p.timed_out);
  EXPECT_EQ(p.joint, 2);
  EXPECT_EQ(p.status, kOff);
  EXPECT_FALSE(p.enable);
  EXPECT_EQ(s.phase(), Phase::kDisabling);
}

TEST(DriveEnable, DisablingWaitsForEveryDriveToDropItsEnable) {
  DriveEnableSequencer s;
  s.set_timeout(10);
  s.request_enable();
  hal::Feedback fb = with_status(kOn, kOn, kOn);
  ASSERT_TRUE(s.poll(0, &fb).became_enabled);
  s.request_disable();
  fb = with_status(kOff, kOn, kOff);
  DriveEnableSequencer::Poll p = s.poll(1, &fb);
  EXPECT_FALSE(p.enable);
  EXPECT_EQ(s.phase(), Phase::kDisabling);
  // Past the timeout the sequence stops waiting without a verdict of its own: a drive that
  // stays enabled is the supervisor's drive-not-disabled fault, checked every cycle.
  p = s.poll(12, &fb);
  EXPECT_FALSE(p.timed_out);
  EXPECT_FALSE(p.enable);
  EXPECT_EQ(s.phase(), Phase::kDisabled);
  s.request_enable();
  s.poll(20, &fb);
  s.request_disable();
  fb = with_status(kOff, kOff, kOff);
  p = s.poll(21, &fb);
  EXPECT_FALSE(p.timed_out);
  EXPECT_EQ(s.phase(), Phase::kDisabled);
}

}  // namespace
}  // namespace llrr::firmware
