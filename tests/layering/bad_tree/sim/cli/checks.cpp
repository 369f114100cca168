// Layering fixture (tests/layering): not built; its includes are what the checker reads.
#include "sim/cli/number_text.h"
#include "sim/yaml/number_syntax.h"
