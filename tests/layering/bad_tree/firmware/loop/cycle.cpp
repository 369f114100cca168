// Layering fixture (tests/layering): not built; its includes are what the checker reads.
#include "firmware/loop/cycle.h"
#include "tests/support/run_command.h"
