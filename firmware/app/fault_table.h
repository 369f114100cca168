#pragma once
// llrr-firmware --list-faults [--json]: every fault code with what the supervisor does about
// it, read from the same functions the supervisor uses (stop_category, fault_scope, the reset rule), so
// the table cannot drift from the code. Non-real-time.
#include <string>

namespace llrr::firmware {

// One line per code: code, name, stop category, scope, reaction, reset.
std::string fault_table_text();
// {"faults": [{"code", "name", "category", "scope", "reaction", "blocks_reset"}, ...]}
std::string fault_table_json();

}  // namespace llrr::firmware
