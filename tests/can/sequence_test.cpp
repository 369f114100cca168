// Sequence counters wrap at 256; 24-bit encoder images extend to the drive's int32 count.
#include <gtest/gtest.h>

#include <random>

#include "hal/can_protocol/sequence.h"

namespace llrr::hal {
namespace {

TEST(Sequence, WrapsAndAgesModulo256) {
  EXPECT_EQ(next_sequence(254), 255);
  EXPECT_EQ(next_sequence(255), 0);
  EXPECT_EQ(sequence_age(5, 5), 0);
  EXPECT_EQ(sequence_age(2, 254), 4);
  EXPECT_EQ(sequence_age(0, 1), 255);
}

TEST(Sequence, JudgesFreshDuplicateAndStaleAcrossTheWrap) {
  EXPECT_EQ(judge_sample(0, false, 0, 0), SampleVerdict::kFresh);
  EXPECT_EQ(judge_sample(0, true, 255, 0), SampleVerdict::kFresh);
  EXPECT_EQ(judge_sample(0, true, 0, 0), SampleVerdict::kDuplicate);
  EXPECT_EQ(judge_sample(1, true, 0, 0), SampleVerdict::kDuplicate);
  EXPECT_EQ(judge_sample(1, true, 254, 255), SampleVerdict::kStale);
  EXPECT_EQ(judge_sample(3, false, 0, 2), SampleVerdict::kStale);
}

TEST(EncoderCounts, SignExtends24Bits) {
  EXPECT_EQ(sign_extend_24(0x000000), 0);
  EXPECT_EQ(sign_extend_24(0x7FFFFF), 8388607);
  EXPECT_EQ(sign_extend_24(0x800000), -8388608);
  EXPECT_EQ(sign_extend_24(0xFFFFFF), -1);
  EXPECT_EQ(sign_extend_24(0xAB000001), 1);  // bits above 24 are ignored
}

TEST(EncoderCounts, ExtensionFollowsTheInt32CounterThroughBothWraps) {
  // A drive counter walking in random steps below 2^23 across the 24-bit and the int32 wrap.
  std::mt19937 rng(3);
  std::uniform_int_distribution<std::int32_t> step(-(1 << 22), (1 << 22));
  std::uint32_t truth = 0x7FF00000u;  // starts near INT32_MAX so the run crosses it
  std::int32_t followed = static_cast<std::int32_t>(truth);
  for (int i = 0; i < 100000; ++i) {
    truth += static_cast<std::uint32_t>(step(rng)) + (i < 50000 ? 4096u : 0u);
    const std::int32_t wire = sign_extend_24(truth);
    followed = extend_encoder_counts(followed, wire);
    ASSERT_EQ(followed, static_cast<std::int32_t>(truth)) << i;
  }
}

TEST(EncoderCounts, ExtensionIsExactAtTheHalfRangeLimit) {
  EXPECT_EQ(extend_encoder_counts(0, sign_extend_24(8388607)), 8388607);
  EXPECT_EQ(extend_encoder_counts(100, sign_extend_24(100 - 8388608)), 100 - 8388608);
  EXPECT_EQ(extend_encoder_counts(8388607, sign_extend_24(8388608)), 8388608);
}

}  // namespace
}  // namespace llrr::hal
