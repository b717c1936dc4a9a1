// Tests of render/offscreen_context.* and render/osmesa_context.cpp: contexts and renderers can
// be created and destroyed many times, and several can be used in turn.
#include "render/offscreen_context.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "render/renderer.hpp"
#include "render_test_util.hpp"

namespace totalsim::render {
namespace {

TEST(OffscreenContextTest, GivesACoreProfileContext) {
  const std::unique_ptr<OffscreenContext> context = CreateOffscreenContext();
  ASSERT_NE(context, nullptr);
  EXPECT_EQ(context->backend(), ContextBackend::kOsmesa);
  EXPECT_NE(context->Description().find("Core Profile"), std::string::npos)
      << context->Description();
}

TEST(OffscreenContextTest, CreateAndDestroyFiftyTimes) {
  for (int i = 0; i < 50; ++i) {
    std::unique_ptr<OffscreenContext> context = CreateOffscreenContext();
    context->MakeCurrent();
    context->MakeCurrent();  // idempotent
  }
}

TEST(OffscreenContextTest, SeveralContextsAtOnce) {
  std::vector<std::unique_ptr<OffscreenContext>> contexts;
  for (int i = 0; i < 5; ++i) contexts.push_back(CreateOffscreenContext());
  for (auto& c : contexts) c->MakeCurrent();
  // Destroyed in reverse order, and not current when destroyed (except the last one made).
  while (!contexts.empty()) contexts.pop_back();
}

TEST(OffscreenContextTest, RendererCreatedAndDestroyedRepeatedly) {
  RenderOptions options = test::SmallOptions();
  options.width = 96;
  options.height = 72;
  Image first;
  // A renderer costs about 0.2 s (shader compilation and first-frame JIT on llvmpipe).
  for (int i = 0; i < 10; ++i) {
    Renderer renderer;
    const Image image = renderer.Render(test::KnownScene(), test::KnownFrame(), options);
    if (i == 0) first = image;
    ASSERT_EQ(image.rgba, first.rgba) << "iteration " << i;
  }
}

TEST(OffscreenContextTest, TwoRenderersInTurnGiveTheSamePictures) {
  Renderer a;
  Renderer b;
  const RenderOptions options = test::SmallOptions();
  const Image a1 = a.Render(test::KnownScene(), test::KnownFrame(), options);
  const Image b1 = b.Render(test::KnownScene(), test::KnownFrame(), options);
  const Image a2 = a.Render(test::KnownScene(), test::KnownFrame(), options);
  EXPECT_EQ(a1.rgba, b1.rgba);
  EXPECT_EQ(a1.rgba, a2.rgba);
}

}  // namespace
}  // namespace totalsim::render
