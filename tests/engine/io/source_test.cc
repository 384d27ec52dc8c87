#include "engine/io/source.h"

#include <opencv2/videoio.hpp>

#include <gtest/gtest.h>

#include "engine/io/atomic_file.h"
#include "engine/io/recorder.h"
#include "tests/support/temp_dir.h"

namespace mt {
namespace {

Frame At(double t, int tag = 0) {
  Frame f;
  f.time_s = t;
  f.image = cv::Mat(2, 2, CV_8UC1, cv::Scalar(tag));
  return f;
}

TEST(FrameGrouper, GroupsFramesByTimestamp) {
  FrameGrouper g(2, 0.01, 1.0);
  g.Push(0, At(0.000, 1));
  EXPECT_FALSE(g.Pop(0.001).has_value());  // camera 1 has not delivered yet
  g.Push(1, At(0.004, 2));
  auto set = g.Pop(0.005);
  ASSERT_TRUE(set.has_value());
  EXPECT_EQ(set->frames[0].image.at<uchar>(0, 0), 1);
  EXPECT_EQ(set->frames[1].image.at<uchar>(0, 0), 2);
  EXPECT_EQ(set->index, 0);
}

TEST(FrameGrouper, DropsStaleFramesToStayAligned) {
  FrameGrouper g(2, 0.01, 1.0);
  g.Push(0, At(0.000, 1));
  g.Push(0, At(0.033, 2));
  g.Push(1, At(0.034, 3));
  auto set = g.Pop(0.04);
  ASSERT_TRUE(set.has_value());
  EXPECT_EQ(set->frames[0].image.at<uchar>(0, 0), 2);  // the 0.000 frame had no partner
  EXPECT_EQ(set->frames[1].image.at<uchar>(0, 0), 3);
}

TEST(FrameGrouper, ACameraThatStopsIsReportedAndTheOthersGoOn) {
  FrameGrouper g(3, 0.01, 0.5);
  for (int i = 0; i < 3; ++i) g.Push(i, At(0.0, i));
  ASSERT_TRUE(g.Pop(0.01).has_value());
  g.Push(0, At(1.0, 10));
  g.Push(2, At(1.0, 12));
  auto set = g.Pop(1.01);  // camera 1 silent for 1 s > 0.5 s timeout
  ASSERT_TRUE(set.has_value());
  EXPECT_TRUE(g.stopped()[1]);
  EXPECT_FALSE(set->frames[1].ok());
  EXPECT_EQ(set->frames[1].error, "camera stopped delivering frames");
  EXPECT_TRUE(set->frames[0].ok());
  EXPECT_TRUE(set->frames[2].ok());
}

TEST(SessionSource, PlaysARecordedSessionWithAMissingFrame) {
  const auto dir = testing::TempDir().string();
  {
    SessionRecorder rec(dir, {"cam0", "cam1"}, 30);
    for (int i = 0; i < 3; ++i) {
      FrameSet s;
      s.frames = {At(i / 30.0, 10 + i), At(i / 30.0, 20 + i)};
      if (i == 1) s.frames[1].image.release();  // dropped by the camera
      rec.Write(s);
    }
    rec.Close();
  }
  SessionSource src(dir);
  EXPECT_EQ(src.FrameCount(), 3);
  EXPECT_EQ(src.CameraNames(), (std::vector<std::string>{"cam0", "cam1"}));
  int n = 0;
  while (auto s = src.Next()) {
    ASSERT_EQ(s->frames.size(), 2u);
    ASSERT_TRUE(s->frames[0].ok());
    EXPECT_EQ(s->frames[0].image.at<cv::Vec3b>(0, 0)[0], 10 + n);
    EXPECT_EQ(s->frames[1].ok(), n != 1);
    if (n == 1) {
      EXPECT_EQ(s->frames[1].error.rfind("missing: ", 0), 0u);
    }
    ++n;
  }
  EXPECT_EQ(n, 3);
  EXPECT_TRUE(src.Seek(2));
  EXPECT_EQ(src.Next()->index, 2);
  EXPECT_FALSE(src.Seek(3));
}

TEST(VideoFileSource, UnopenableFileNamesIt) {
  const std::string msg = testing::InputErrorOf([] { VideoFileSource({"cam0"}, {"/nonexistent/v.avi"}); });
  EXPECT_EQ(msg, "/nonexistent/v.avi: no such video file");
}

TEST(VideoFileSource, PlaysVideoFilesInLockStep) {
  const auto dir = testing::TempDir();
  std::vector<std::string> paths;
  for (int c = 0; c < 2; ++c) {
    paths.push_back((dir / ("cam" + std::to_string(c) + ".avi")).string());
    cv::VideoWriter w(paths.back(), cv::CAP_OPENCV_MJPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 25, cv::Size(64, 48));
    ASSERT_TRUE(w.isOpened());
    for (int i = 0; i < 5; ++i) w.write(cv::Mat(48, 64, CV_8UC3, cv::Scalar(40 * i + 20 * c, 0, 0)));
  }
  VideoFileSource src({"cam0", "cam1"}, paths);
  EXPECT_EQ(src.FrameCount(), 5);
  EXPECT_DOUBLE_EQ(src.Fps(), 25);
  int n = 0;
  while (auto s = src.Next()) {
    ASSERT_EQ(s->frames.size(), 2u);
    ASSERT_TRUE(s->frames[0].ok() && s->frames[1].ok());
    // MJPEG is lossy: the blue level of each frame survives within a few DN
    EXPECT_NEAR(s->frames[0].image.at<cv::Vec3b>(20, 30)[0], 40 * n, 6);
    EXPECT_NEAR(s->frames[1].image.at<cv::Vec3b>(20, 30)[0], 40 * n + 20, 6);
    ++n;
  }
  EXPECT_EQ(n, 5);
}

}  // namespace
}  // namespace mt
