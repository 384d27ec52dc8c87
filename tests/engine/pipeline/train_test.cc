// train: candidate values, and a search that must recover from settings
// that find nothing.
#include "engine/pipeline/train.h"

#include <gtest/gtest.h>

#include "engine/sim/session_writer.h"
#include "tests/support/temp_dir.h"

namespace mt::pipeline {
namespace {

TEST(Train, CandidateValuesStepAboutTheValueWithinTheRange) {
  EXPECT_EQ(CandidateValues(10, 1, 100), (std::vector<double>{6, 8, 12.5, 16}));
  EXPECT_EQ(CandidateValues(10, 9, 12), (std::vector<double>{9, 12}));   // clamped, duplicates dropped
  EXPECT_EQ(CandidateValues(0, 0, 0.5), (std::vector<double>{0.025, 0.075}));  // zero: steps of the range
  EXPECT_TRUE(CandidateValues(1, 1, 1).empty());
}

TEST(Train, RecoversFromSettingsThatFindNothing) {
  const std::string dir = (testing::TempDir() / "s").string();
  sim::MirrorSessionOptions so;
  so.frames = 12;
  so.seed = 3;
  sim::WriteMirrorSession(dir, so);
  // Only perfect detections kept: next to none.
  Settings start;
  start.detector.min_score = 1.0;
  TrainOptions to;
  to.rounds = 1;
  const TrainReport r = Train({dir}, start, to);
  ASSERT_EQ(r.sessions.size(), 1u);
  EXPECT_LT(r.sessions[0].recall_before, 0.05);
  EXPECT_GT(r.sessions[0].recall_after, 0.1);
  EXPECT_GT(r.sessions[0].after, r.sessions[0].before);
  EXPECT_LT(r.settings.detector.min_score, 1.0);
  bool listed = false;
  for (const auto& c : r.changed) listed |= c.section == "detector" && c.name == "min_score" && c.from == 1.0;
  EXPECT_TRUE(listed);
  EXPECT_GT(r.evaluations, 20);
}

TEST(Train, ASessionWithoutGroundTruthIsBadInput) {
  const auto dir = testing::TempDir() / "s";
  sim::MirrorSessionOptions so;
  so.frames = 2;
  sim::WriteMirrorSession(dir.string(), so);
  std::filesystem::remove(dir / "groundtruth_cameras.csv");
  std::filesystem::remove(dir / "groundtruth.csv");
  const std::string msg = testing::InputErrorOf([&] { Train({dir.string()}, Settings{}, TrainOptions{}); });
  EXPECT_NE(msg.find("no ground truth"), std::string::npos) << msg;
}

}  // namespace
}  // namespace mt::pipeline
