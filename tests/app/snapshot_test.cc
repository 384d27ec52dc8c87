// Every GUI view rendered offscreen (OSMesa) against screenshots/, which
// `mirrortrack snapshot --out screenshots` writes. A stored image changes only
// on purpose: regenerate it with that command and look at it.
#include <set>

#include <opencv2/imgproc.hpp>

#include <gtest/gtest.h>

#include "app/gui/gui_main.h"
#include "tests/support/snapshot.h"

namespace {

TEST(Snapshot, EveryViewMatchesItsStoredImage) {
  const auto views = mt::gui::RenderSnapshots();
  ASSERT_GE(views.size(), 5u);
  for (const auto& v : views)
    EXPECT_TRUE(mt::testing::MatchesSnapshot(v.image, std::string(MT_SOURCE_DIR) + "/screenshots/" + v.name + ".png", v.name));
}

TEST(Snapshot, ViewsAreDifferentAndNotBlank) {
  const auto views = mt::gui::RenderSnapshots(640, 400);
  std::set<std::string> names;
  for (size_t i = 0; i < views.size(); ++i) {
    names.insert(views[i].name);
    cv::Scalar mean, sd;
    cv::meanStdDev(views[i].image, mean, sd);
    EXPECT_GT(sd[0] + sd[1] + sd[2], 30) << views[i].name << " looks blank";
    for (size_t j = 0; j < i; ++j)
      EXPECT_GT(cv::norm(views[i].image, views[j].image, cv::NORM_L1) / views[i].image.total(), 5.0)
          << views[i].name << " vs " << views[j].name;
  }
  EXPECT_EQ(names.size(), views.size());
}

}  // namespace
