// The hand panel driven offscreen: a box dragged over the hand with
// synthetic mouse input calibrates skin; the water surface ripples.
#include <gtest/gtest.h>
#include <imgui.h>

#include "app/gui/backend.h"
#include "app/gui/hand_panel.h"
#include "app/gui/water_surface.h"

namespace mt::gui {
namespace {

TEST(WaterSurface, ADropSpreadsAsARingAndDies) {
  WaterSurface w(40, 40);
  w.Drop(0.5, 0.5, 5.0);
  const double start = w.MaxAbsHeight();
  EXPECT_NEAR(start, 5.0, 0.5);
  EXPECT_EQ(w.Height(30, 20), 0.0);
  for (int i = 0; i < 20; ++i) w.Step(1.0 / 30);  // 0.67 s at 12 cells/s: the ring is ~8 cells out
  double ring = 0;
  for (int x = 25; x <= 32; ++x) ring = std::max(ring, std::abs(w.Height(x, 20)));
  EXPECT_GT(ring, 0.05);
  for (int i = 0; i < 300; ++i) w.Step(1.0 / 30);  // 10 s more: damped away
  EXPECT_LT(w.MaxAbsHeight(), 0.05 * start);
}

TEST(HandPanel, DraggingABoxOverTheHandCalibratesSkin) {
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;
  {
    OffscreenBackend backend(1280, 800);
    HandState st("", 1, /*playing=*/false);
    st.Seek(45);
    auto frame = [&](ImVec2 mouse, bool down) {
      ImGuiIO& io = ImGui::GetIO();
      io.MousePos = mouse;
      io.MouseDown[0] = down;
      backend.NewFrame();
      DrawHandPanel(st, ImVec2(0, 0), backend.Size());
      backend.EndFrame();
    };
    frame(ImVec2(-1, -1), false);
    frame(ImVec2(-1, -1), false);
    ASSERT_FALSE(st.skin_from_user());
    ASSERT_TRUE(st.result().palm_px.has_value());
    // A box on the palm, in image pixels, to screen.
    const cv::Point2d palm = *st.result().palm_px;
    const float r = static_cast<float>(0.6 * st.result().palm_radius_px);
    const ImVec2 a = st.last_view.ToScreen(ImVec2(static_cast<float>(palm.x) - r, static_cast<float>(palm.y) - r));
    const ImVec2 b = st.last_view.ToScreen(ImVec2(static_cast<float>(palm.x) + r, static_cast<float>(palm.y) + r));
    frame(a, false);
    frame(a, true);  // press on the image
    frame(ImVec2(0.5f * (a.x + b.x), 0.5f * (a.y + b.y)), true);
    frame(b, true);
    frame(b, false);  // release: calibrate
    EXPECT_TRUE(st.skin_from_user());
    // The user's model finds skin on the hand: most of the depth blob's
    // palm is classified skin, and the tracker still sees five fingers.
    const hand::HandResult& res = st.result();
    ASSERT_FALSE(res.skin_mask.empty());
    const cv::Rect palm_box(cv::Point(cvRound(palm.x - r), cvRound(palm.y - r)), cv::Point(cvRound(palm.x + r), cvRound(palm.y + r)));
    EXPECT_GT(cv::countNonZero(res.skin_mask(palm_box)), 0.8 * palm_box.area());
    EXPECT_EQ(res.tips.size(), 5u);
  }
  ImGui::DestroyContext();
}

}  // namespace
}  // namespace mt::gui
