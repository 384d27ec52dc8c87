#include "engine/io/session.h"

#include <opencv2/imgcodecs.hpp>

#include <gtest/gtest.h>

#include "engine/io/atomic_file.h"
#include "tests/support/temp_dir.h"

namespace mt {
namespace {

TEST(Session, MirrorInfoRoundTrips) {
  const auto dir = testing::TempDir().string();
  SessionInfo info;
  info.cameras = {"cam0", "cam1", "cam2"};
  info.fps = 60;
  info.frames = 12;
  info.display = {400, 250};
  WriteSessionInfo(dir, info);
  const SessionInfo r = ReadSessionInfo(dir);
  EXPECT_EQ(r.kind, SessionKind::kMirror);
  EXPECT_EQ(r.cameras, info.cameras);
  EXPECT_EQ(r.fps, 60);
  EXPECT_EQ(r.frames, 12);
  EXPECT_EQ(r.display, info.display);
}

TEST(Session, DepthInfoRoundTrips) {
  const auto dir = testing::TempDir().string();
  SessionInfo info;
  info.kind = SessionKind::kDepth;
  info.frames = 3;
  info.intrinsics = {476.007, 476.007, 313.683, 242.755};
  info.depth_units_mm = 0.125;
  WriteSessionInfo(dir, info);
  const SessionInfo r = ReadSessionInfo(dir);
  EXPECT_EQ(r.kind, SessionKind::kDepth);
  EXPECT_EQ(r.intrinsics, info.intrinsics);
  EXPECT_EQ(r.depth_units_mm, 0.125);
}

TEST(Session, BadSessionJsonNamesTheField) {
  const auto dir = testing::TempDir();
  auto err = [&](const std::string& text) {
    WriteFileAtomic((dir / "session.json").string(), text);
    const std::string m = testing::InputErrorOf([&] { ReadSessionInfo(dir.string()); });
    return m.substr(m.find("session.json"));
  };
  EXPECT_EQ(err(R"({"kind": "stereo", "frames": 1})"), "session.json: kind: expected \"mirror\" or \"depth\", got \"stereo\"");
  EXPECT_EQ(err(R"({"kind": "mirror", "frames": 1, "cameras": []})"), "session.json: cameras: no cameras");
  EXPECT_EQ(err(R"({"kind": "mirror", "frames": -1, "cameras": ["a"]})"), "session.json: frames: must not be negative");
  EXPECT_EQ(err(R"({"kind": "mirror", "frames": 1, "cameras": ["../x"]})"),
            "session.json: cameras[0]: not a valid camera folder name");
  EXPECT_EQ(err(R"({"kind": "depth", "frames": 1, "intrinsics": {"fx": 1, "fy": 1, "cx": 1}})"),
            "session.json: intrinsics.cy: missing");
  const auto empty = testing::TempDir() / "empty";
  std::filesystem::create_directories(empty);
  EXPECT_NE(testing::InputErrorOf([&] { ReadSessionInfo(empty.string()); }).find("not a session directory"),
            std::string::npos);
}

TEST(Session, MissingAndCorruptFramesAreReportedNotThrown) {
  const auto dir = testing::TempDir().string();
  cv::Mat img(48, 64, CV_8UC3, cv::Scalar(10, 20, 30));
  std::filesystem::create_directories(dir + "/cam0");
  WriteImageAtomic(FramePath(dir, "cam0", 0), img);
  WriteFileAtomic(FramePath(dir, "cam0", 1), "not a png at all");
  const Frame ok = LoadMirrorFrame(dir, "cam0", 0, 30);
  ASSERT_TRUE(ok.ok());
  EXPECT_EQ(ok.image.at<cv::Vec3b>(5, 5), cv::Vec3b(10, 20, 30));
  const Frame corrupt = LoadMirrorFrame(dir, "cam0", 1, 30);
  EXPECT_FALSE(corrupt.ok());
  EXPECT_EQ(corrupt.error, "unreadable: " + FramePath(dir, "cam0", 1));
  const Frame missing = LoadMirrorFrame(dir, "cam0", 2, 30);
  EXPECT_FALSE(missing.ok());
  EXPECT_EQ(missing.error, "missing: " + FramePath(dir, "cam0", 2));
  EXPECT_NEAR(missing.time_s, 2 / 30.0, 1e-12);
}

TEST(Session, FramePathHasSixDigits) { EXPECT_EQ(FramePath("/s", "cam1", 42), "/s/cam1/000042.png"); }

}  // namespace
}  // namespace mt
