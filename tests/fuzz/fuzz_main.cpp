// One libFuzzer binary per target (FUZZ_TARGET names it; see targets.h).
#include "targets.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) { return vks::fuzz::FUZZ_TARGET(data, size); }
