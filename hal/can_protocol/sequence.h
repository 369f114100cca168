#pragma once
// 8-bit sequence counters and 24-bit encoder counts: the two wrapping fields of the protocol.
// Pure, constexpr; real-time safe.
#include <cstddef>
#include <cstdint>

namespace llrr::hal {

constexpr std::uint8_t next_sequence(std::uint8_t s) noexcept { return static_cast<std::uint8_t>(s + 1u); }

// How many commands ago the answered one was sent: 0 = the latest, modulo 256.
constexpr std::uint8_t sequence_age(std::uint8_t latest_sent, std::uint8_t answered) noexcept {
  return static_cast<std::uint8_t>(latest_sent - answered);
}

enum class SampleVerdict : std::uint8_t {
  kFresh,      // answers the latest command and was not seen before
  kDuplicate,  // same sequence as the sample already accepted
  kStale,      // answers an older command (late frame, or a drive that stopped updating)
};

// `have_previous` false before the first accepted sample of a session.
constexpr SampleVerdict judge_sample(std::uint8_t latest_sent, bool have_previous, std::uint8_t previous_answered,
                                     std::uint8_t answered) noexcept {
  if (have_previous && answered == previous_answered) return SampleVerdict::kDuplicate;
  return sequence_age(latest_sent, answered) == 0 ? SampleVerdict::kFresh : SampleVerdict::kStale;
}

// The joint-sensor schedule: after answering the command with sequence `s`, drive `joint`
// (0 hip, 1 knee, 2 ankle) also sends its joint-sensor frame when s % period == joint. The
// schedule repeats with the 8-bit sequence, every 256 commands; a period that does not
// divide 256 gives one short interval at the wrap (255 -> 0).
constexpr bool joint_sensor_due(std::uint8_t sequence, int period_cycles, std::size_t joint) noexcept {
  return period_cycles > 0 && static_cast<std::size_t>(sequence % period_cycles) == joint;
}

inline constexpr int kEncoderWireBits = 24;

// Sign-extends the low 24 bits of `v`.
constexpr std::int32_t sign_extend_24(std::uint32_t v) noexcept {
  v &= 0xFFFFFFu;
  return static_cast<std::int32_t>(v ^ 0x800000u) - 0x800000;
}

// Follows the drive's int32 counter from its 24-bit wire image: exact while consecutive
// accepted samples differ by less than 2^23 counts (at 1 kHz that is > 8e9 counts/s).
// The result wraps as int32, as hal::JointFeedback::encoder_counts does.
constexpr std::int32_t extend_encoder_counts(std::int32_t previous, std::int32_t wire) noexcept {
  const std::uint32_t delta = static_cast<std::uint32_t>(wire) - static_cast<std::uint32_t>(previous);
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(previous) +
                                   static_cast<std::uint32_t>(sign_extend_24(delta)));
}

}  // namespace llrr::hal
