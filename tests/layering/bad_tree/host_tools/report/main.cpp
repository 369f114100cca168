// Layering fixture (tests/layering): not built; its includes are what the checker reads.
#include "firmware/app/session_report.h"
#include "host_tools/plot/plot.h"
