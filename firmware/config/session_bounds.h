#pragma once
// Bounds a session must fit before anything is enabled: its length against the board's
// max_session_s, and its telemetry against the free disk space of the output directory.
// Not real-time.
#include <cstdint>
#include <optional>
#include <string>

#include "firmware/config/board_config.h"

namespace llrr::firmware {

// planned_s: how long the session will run; origin says where that comes from (the
// exercise, or --duration) for the message. A refusal names max_session_s, both values and
// the board file.
std::optional<std::string> session_length_refusal(const BoardConfig& board, double planned_s,
                                                  const std::string& origin);

// The most bytes one telemetry.csv row can take: a row of the widest values every column can
// print, measured through the CSV writer itself.
std::uint64_t telemetry_row_bytes_bound();

// Header + rows x telemetry_row_bytes_bound(), plus 5 % and 16 MiB for summary.json, the
// plots and the file system's own blocks.
std::uint64_t telemetry_size_estimate_bytes(std::uint64_t rows);

// Bytes an unprivileged writer may still use under dir (statvfs f_bavail x f_frsize), or
// nothing when dir cannot be inspected.
std::optional<std::uint64_t> free_disk_bytes(const std::string& dir);

// Refuses when the estimate for `rows` exceeds free_bytes (nothing: the free space is unknown),
// with the estimate, the free space and the directory in the message.
std::optional<std::string> telemetry_space_refusal(const std::string& out_dir, std::uint64_t rows,
                                                   std::optional<std::uint64_t> free_bytes);

}  // namespace llrr::firmware
