#pragma once
// llrr-controller --sessions-dir ROOT: each session gets a folder of its own,
// ROOT/<UTC time of start, e.g. 20261218T135900Z>/ (the service's /var/lib/llrr/sessions).
// Not real-time.
#include <ctime>
#include <string>

namespace llrr::firmware {

// The folder name for a session started at `t` (UTC, ISO 8601 basic format).
std::string session_dir_name(std::time_t t);

// Creates ROOT (and its parents) and then a new folder for this session, never one that
// exists: two sessions in the same second get NAME and NAME-2, ... Returns its path; throws
// std::runtime_error naming the path when it cannot.
std::string create_session_dir(const std::string& root, std::time_t t);

}  // namespace llrr::firmware
