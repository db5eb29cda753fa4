#include "sim/render/egl_context.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "tests/sim/render/egl_test_fixture.h"

namespace nicobench::render {
namespace {

using EglContextTest = EglTest;

TEST_F(EglContextTest, ReportsADesktopGlCoreContextOfAtLeast33) {
  EXPECT_FALSE(context().renderer().empty());
  EXPECT_NE(context().renderer(), "(unknown)");
  // GL_VERSION begins "major.minor".
  const std::string version = context().gl_version();
  ASSERT_GE(version.size(), 3U);
  const int major = version[0] - '0';
  const int minor = version[2] - '0';
  EXPECT_TRUE(major > 3 || (major == 3 && minor >= 3)) << version;
  EXPECT_GE(context().max_samples(), 1);
  EXPECT_TRUE(context().platform_name() == "surfaceless" || context().platform_name() == "device");
}

TEST_F(EglContextTest, TwoContextsCoexistAndEndIndependently) {
  {
    EglContext second;
    EXPECT_EQ(second.renderer(), context().renderer());
  }
  // The first context's display survives the second's destruction.
  EXPECT_NO_THROW(context().MakeCurrent());
}

// Restores NICOBENCH_EGL_PLATFORM after a test sets it.
class PlatformOverride {
 public:
  explicit PlatformOverride(const char* value) { setenv("NICOBENCH_EGL_PLATFORM", value, 1); }
  ~PlatformOverride() { unsetenv("NICOBENCH_EGL_PLATFORM"); }
};

TEST_F(EglContextTest, EachPlatformCanBeForcedWhereOffered) {
  for (const char* platform : {"surfaceless", "device"}) {
    PlatformOverride override_platform(platform);
    try {
      EglContext forced;
      EXPECT_EQ(forced.platform_name(), platform);
    } catch (const EglUnavailableError& e) {
      // One platform may be missing; the message must name it.
      EXPECT_NE(std::string(e.what()).find(platform), std::string::npos) << e.what();
    }
  }
  context().MakeCurrent();
}

TEST(EglContextErrorTest, UnknownPlatformOverrideIsAnInputError) {
  PlatformOverride override_platform("x11");
  try {
    EglContext context;
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("NICOBENCH_EGL_PLATFORM"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace nicobench::render
