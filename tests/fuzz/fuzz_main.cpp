// The libFuzzer entry point, built once per target with HVCAST_FUZZ_BODY naming its body in
// fuzz_bodies.h (tests/fuzz/CMakeLists.txt).
#include <cstddef>
#include <cstdint>

#include "fuzz/fuzz_bodies.h"

// The shared fixture is built here, outside the per-input timeout (-timeout=10).
extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  hvc::fuzz::prepare();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  hvc::fuzz::HVCAST_FUZZ_BODY(data, size);
  return 0;
}
