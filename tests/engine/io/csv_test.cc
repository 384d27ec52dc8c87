#include "engine/io/csv.h"

#include <gtest/gtest.h>

#include "tests/support/temp_dir.h"

namespace mt {
namespace {

template <class Row, class Eq>
void ExpectRoundTrip(const std::vector<Row>& rows, Eq eq) {
  const std::string path = (testing::TempDir() / "rows.csv").string();
  WriteCsvRows(path, rows);
  const std::vector<Row> back = ReadCsvRows<Row>(path);
  ASSERT_EQ(back.size(), rows.size());
  for (size_t i = 0; i < rows.size(); ++i) EXPECT_TRUE(eq(rows[i], back[i])) << "row " << i;
}

TEST(Csv, EveryFormatRoundTrips) {
  ExpectRoundTrip(std::vector<TrackRow>{{0, 0.0, 1, 10.5, 20.25, 0.125, 91.5, 45.0, "touch"},
                                        {1, 0.0333333333, 2, 100, 200, 12.5, -179.5, 30, "hover"}},
                  [](const TrackRow& a, const TrackRow& b) {
                    return a.frame == b.frame && std::abs(a.time_s - b.time_s) < 1e-9 && a.id == b.id &&
                           a.x_mm == b.x_mm && a.z_mm == b.z_mm && a.yaw_deg == b.yaw_deg && a.state == b.state;
                  });
  ExpectRoundTrip(std::vector<DetectionRow>{{3, "cam2", 320.5, 240.25, 88.5, 0.75}},
                  [](const DetectionRow& a, const DetectionRow& b) {
                    return a.frame == b.frame && a.camera == b.camera && a.u == b.u && a.v == b.v && a.score == b.score;
                  });
  ExpectRoundTrip(std::vector<FingertipRow>{{7, "thumb", 100.5, 80.25, -20.5, 10.125, 512.5}},
                  [](const FingertipRow& a, const FingertipRow& b) {
                    return a.frame == b.frame && a.finger == b.finger && a.u == b.u && a.z_mm == b.z_mm;
                  });
  ExpectRoundTrip(std::vector<GroundTruthTipRow>{{5, 0, 131.145558, 71.9554014, 0, 90.5, 47.5, true}},
                  [](const GroundTruthTipRow& a, const GroundTruthTipRow& b) {
                    return a.frame == b.frame && a.x_mm == b.x_mm && a.y_mm == b.y_mm && a.touching == b.touching;
                  });
  ExpectRoundTrip(std::vector<GroundTruthViewRow>{{5, "cam1", 2, 10.5, 20.5, true}},
                  [](const GroundTruthViewRow& a, const GroundTruthViewRow& b) {
                    return a.camera == b.camera && a.u == b.u && a.hidden == b.hidden;
                  });
  ExpectRoundTrip(std::vector<DepthGroundTruthRow>{{2, "little", 160.5, 120.25, 612.5}},
                  [](const DepthGroundTruthRow& a, const DepthGroundTruthRow& b) {
                    return a.finger == b.finger && a.u == b.u && a.depth_mm == b.depth_mm;
                  });
}

TEST(Csv, BadRowsNameFileLineAndColumn) {
  auto err = [](const std::string& text) {
    return testing::InputErrorOf([&] { ParseCsvRows<TrackRow>(text, "tracks.csv"); });
  };
  const std::string h = "frame,time_s,id,x_mm,y_mm,z_mm,yaw_deg,pitch_deg,state\n";
  EXPECT_EQ(err("frame,id\n"), "tracks.csv: line 1: expected header '" + h.substr(0, h.size() - 1) + "'");
  EXPECT_EQ(err(h + "0,0,1,1,2,3,4,5,touch\n1,0.1,1,abc,2,3,4,5,touch\n"),
            "tracks.csv: line 3: x_mm: expected a number, got 'abc'");
  EXPECT_EQ(err(h + "0,0,1,1,2,nan,4,5,touch\n"), "tracks.csv: line 2: z_mm: expected a finite number, got 'nan'");
  EXPECT_EQ(err(h + "0,0,1,1,2,3,4,5,pressed\n"), "tracks.csv: line 2: state: expected touch or hover, got 'pressed'");
  EXPECT_EQ(err(h + "0,0,1,1\n"), "tracks.csv: line 2: expected 9 fields, got 4");
  EXPECT_EQ(err(""), "tracks.csv: line 1: empty file, expected the header");
  EXPECT_EQ(testing::InputErrorOf([] {
              ParseCsvRows<FingertipRow>("frame,finger,u,v,x_mm,y_mm,z_mm\n0,pinky,1,2,3,4,5\n", "f.csv");
            }),
            "f.csv: line 2: finger: expected thumb, index, middle, ring or little, got 'pinky'");
}

TEST(Csv, AcceptsWindowsLineEnds) {
  const auto rows = ParseCsvRows<DetectionRow>("frame,camera,u,v,yaw_deg,score\r\n1,cam0,2,3,4,0.5\r\n", "d.csv");
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].camera, "cam0");
  EXPECT_EQ(rows[0].score, 0.5);
}

}  // namespace
}  // namespace mt
