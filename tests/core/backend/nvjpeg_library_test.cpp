// Loading nvJPEG at run time: a library that is not there is a clear error naming what was
// tried, never a crash; the encoder itself is tested through the CUDA backend
// (render_outputs_test.cpp) where a GPU and the library exist.
#include <gtest/gtest.h>

#include "core/backend/backend.h"

#if HVCAST_HAVE_CUDA
#include "core/backend/nvjpeg_library.h"

namespace hvc {
namespace {

TEST(NvjpegLibrary, AMissingLibraryIsAnErrorNamingWhatWasTried) {
  auto lib = NvjpegLibrary::load({"libhvcast-no-such-nvjpeg.so.1", "libhvcast-nor-this.so"});
  ASSERT_FALSE(lib.ok());
  EXPECT_EQ(lib.status().code(), StatusCode::kUnavailable);
  EXPECT_NE(lib.status().message().find("libhvcast-no-such-nvjpeg.so.1"), std::string::npos);
  EXPECT_NE(lib.status().message().find("libhvcast-nor-this.so"), std::string::npos);
}

TEST(NvjpegLibrary, ALibraryWithoutTheEncoderIsAnErrorNamingTheMissingCall) {
  // libz opens but has none of nvJPEG's entry points.
  auto lib = NvjpegLibrary::load({"libz.so.1"});
  ASSERT_FALSE(lib.ok());
  EXPECT_NE(lib.status().message().find("libz.so.1 has no nvjpegCreateSimple"), std::string::npos)
      << lib.status().message();
}

}  // namespace
}  // namespace hvc
#endif
