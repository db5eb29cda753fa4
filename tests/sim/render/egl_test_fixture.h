// A GoogleTest fixture with one EGL context per test suite. Where EGL cannot give an
// OpenGL 3.3 context (no Mesa, no GPU driver), every test using it is skipped, visibly,
// with the reason EGL gave.
#pragma once

#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "sim/render/egl_context.h"

namespace nicobench::render {

class EglTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    try {
      context_ = std::make_unique<EglContext>();
    } catch (const EglUnavailableError& e) {
      skip_reason_ = e.what();
    }
  }
  static void TearDownTestSuite() { context_.reset(); }
  void SetUp() override {
    if (context_ == nullptr) GTEST_SKIP() << "EGL unavailable: " << skip_reason_;
    context_->MakeCurrent();
  }
  EglContext& context() { return *context_; }

  static inline std::unique_ptr<EglContext> context_;
  static inline std::string skip_reason_;
};

}  // namespace nicobench::render
