// Runs the real executable, as a user or script would.
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/mirror/fast_image.h"
#include "engine/io/csv.h"
#include "engine/io/session.h"
#include "tests/support/temp_dir.h"

namespace {

struct CmdResult {
  int code = -1;
  std::string out, err;
};

CmdResult Exec(const std::string& args, const std::string& env = "") {
  // one file per call: ctest runs several of these test processes at once
  static int calls = 0;
  const std::string err_file = (std::filesystem::temp_directory_path() /
                                ("mt_cli_test_err_" + std::to_string(::getpid()) + "_" + std::to_string(calls++) + ".txt"))
                                   .string();
  const std::string cmd = env + (env.empty() ? "" : " ") + std::string(MT_EXE) + " " + args + " 2>" + err_file;
  CmdResult r;
  FILE* p = popen(cmd.c_str(), "r");
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  FILE* e = fopen(err_file.c_str(), "r");
  while (e && (n = fread(buf.data(), 1, buf.size(), e)) > 0) r.err.append(buf.data(), n);
  if (e) fclose(e);
  std::filesystem::remove(err_file);
  return r;
}

std::string LastLine(const std::string& s) {
  std::string t = s;
  while (!t.empty() && t.back() == '\n') t.pop_back();
  return t.substr(t.rfind('\n') == std::string::npos ? 0 : t.rfind('\n') + 1);
}

TEST(Cli, HelpListsSubcommandsAndExitsZero) {
  const CmdResult r = Exec("--help");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("simulate"), std::string::npos);
  const CmdResult s = Exec("simulate --help");
  EXPECT_EQ(s.code, 0);
  EXPECT_NE(s.out.find("--frames"), std::string::npos);
  EXPECT_NE(s.out.find("--seed"), std::string::npos);
}

TEST(Cli, SimulateWritesASessionAndEndsWithJson) {
  const auto dir = mt::testing::TempDir() / "s";
  const CmdResult r = Exec("simulate --out " + dir.string() + " --frames 3 --seed 2");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(LastLine(r.out));
  EXPECT_EQ(j["command"], "simulate");
  EXPECT_EQ(j["frames"], 3);
  EXPECT_EQ(j["cameras"], 3);
  EXPECT_EQ(mt::ReadSessionInfo(dir.string()).frames, 3);
  const CmdResult d = Exec("simulate --kind depth --out " + (dir.parent_path() / "d").string() + " --frames 2");
  ASSERT_EQ(d.code, 0) << d.err;
  EXPECT_EQ(mt::ReadSessionInfo((dir.parent_path() / "d").string()).kind, mt::SessionKind::kDepth);
}

TEST(Cli, BadInputExitsTwoWithOneClearLine) {
  const auto dir = mt::testing::TempDir() / "s";
  EXPECT_EQ(Exec("simulate --out " + dir.string() + " --frames 0").code, 2);
  EXPECT_EQ(Exec("simulate --out " + dir.string() + " --kind stereo").code, 2);
  EXPECT_EQ(Exec("simulate").code, 2);  // --out is required
  EXPECT_EQ(Exec("no-such-command").code, 2);
  ASSERT_EQ(Exec("simulate --out " + dir.string() + " --frames 1").code, 0);
  const CmdResult again = Exec("simulate --out " + dir.string() + " --frames 1");
  EXPECT_EQ(again.code, 2);
  EXPECT_EQ(again.err, "mirrortrack: " + dir.string() + ": already holds a session (use --force to overwrite)\n");
}

}  // namespace

// ---------------------------------------------------------------- calibrate

#include "engine/io/atomic_file.h"
#include "engine/io/calibration_file.h"
#include "engine/sim/box_clicks.h"

namespace {

struct CalFiles {
  std::string box, clicks, out;
  mt::Clicks clicks_data;
};

CalFiles WriteSimulatedClicks(const std::filesystem::path& dir) {
  const mt::sim::Rig rig = mt::sim::MakeRig(mt::sim::RigOptions{});
  const mt::sim::SimBox box = mt::sim::MakeSimBox48(rig.display);
  CalFiles f{(dir / "box48.json").string(), (dir / "clicks.json").string(), (dir / "cal.yaml").string(), {}};
  f.clicks_data = mt::sim::SimulateClicks(rig, box, mt::sim::ClickOptions{});
  mt::WriteBoxFile(f.box, box.box);
  mt::WriteClicksFile(f.clicks, f.clicks_data);
  return f;
}

TEST(CliCalibrate, WritesTheCalibrationAndSummarisesIt) {
  const auto dir = mt::testing::TempDir();
  const CalFiles f = WriteSimulatedClicks(dir);
  const CmdResult r = Exec("calibrate --box " + f.box + " --clicks " + f.clicks + " --out " + f.out);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(LastLine(r.out));
  EXPECT_EQ(j["command"], "calibrate");
  ASSERT_EQ(j["cameras"].size(), 3u);
  for (const auto& c : j["cameras"]) {
    EXPECT_LT(c["rms_px"].get<double>(), 0.6) << c["name"];  // 0.25 px clicks
    EXPECT_GT(c["reflections"].get<int>(), 0);
    EXPECT_TRUE(c["params"].contains("f"));
    EXPECT_TRUE(c["params"]["f"]["sd"].is_number());
    EXPECT_TRUE(c["suspects"].empty());
    // every click's residual through the written model
    EXPECT_EQ(c["residuals"].size(),
              static_cast<size_t>(c["points"].get<int>() + c["reflections"].get<int>() + c["display_corners"].get<int>()));
    double s2 = 0;
    for (const auto& e : c["residuals"]) s2 += std::pow(e["dx_px"].get<double>(), 2) + std::pow(e["dy_px"].get<double>(), 2);
    EXPECT_NEAR(std::sqrt(s2 / c["residuals"].size()), c["opencv_rms_px"].get<double>(), 1e-6);
  }
  EXPECT_EQ(j["pairs"].size(), 3u);
  const mt::Calibration cal = mt::ReadCalibrationFile(f.out);
  ASSERT_EQ(cal.cameras.size(), 3u);
  EXPECT_TRUE(cal.cameras[0].tsai.has_value());
  // OpenCV's model reproduces the clicks about as well as Tsai's
  EXPECT_LT(cal.cameras[0].reprojection_rms_px.value(), 0.6);
}

TEST(CliCalibrate, AWrongClickIsNamed) {
  const auto dir = mt::testing::TempDir();
  CalFiles f = WriteSimulatedClicks(dir);
  auto& pts = f.clicks_data.cameras.at("cam1").points;
  int idx = -1;
  for (size_t i = 0; i < pts.size() && idx < 0; ++i)
    if (pts[i]) idx = static_cast<int>(i);
  ASSERT_GE(idx, 0);
  *pts[idx] += cv::Point2d(8, -6);  // 10 px off
  mt::WriteClicksFile(f.clicks, f.clicks_data);
  const CmdResult r = Exec("calibrate --box " + f.box + " --clicks " + f.clicks + " --out " + f.out);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(LastLine(r.out));
  bool named = false;
  for (const auto& c : j["cameras"])
    for (const auto& s : c["suspects"])
      named = named || (c["name"] == "cam1" && s["group"] == "points" && s["index"] == idx);
  EXPECT_TRUE(named) << j.dump();
  EXPECT_NE(r.err.find("cam1: points[" + std::to_string(idx) + "]"), std::string::npos) << r.err;
}

// The box at a second marked place: a second --box/--clicks pair; every
// camera uses both, a wrong click there is named with its file, and the
// pairs must match up.
TEST(CliCalibrate, TwoPlacementsOfTheBox) {
  const auto dir = mt::testing::TempDir();
  const CalFiles f = WriteSimulatedClicks(dir);
  const mt::sim::Rig rig = mt::sim::MakeRig(mt::sim::RigOptions{});
  const mt::sim::SimBox second = mt::sim::MakeSimBox48Second(rig.display);
  const std::string box_b = (dir / "box48_b.json").string(), clicks_b = (dir / "clicks_b.json").string();
  mt::sim::ClickOptions co;
  co.seed = 5;
  mt::Clicks cb = mt::sim::SimulateClicks(rig, second, co);
  auto& pts = cb.cameras.at("cam0").points;
  int idx = -1;
  for (size_t i = 0; i < pts.size() && idx < 0; ++i)
    if (pts[i]) idx = static_cast<int>(i);
  ASSERT_GE(idx, 0);
  *pts[idx] += cv::Point2d(-9, 5);
  mt::WriteBoxFile(box_b, second.box);
  mt::WriteClicksFile(clicks_b, cb);
  const std::string both = " --box " + f.box + " --clicks " + f.clicks + " --box " + box_b + " --clicks " + clicks_b;
  CmdResult r = Exec("calibrate" + both + " --out " + f.out);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(LastLine(r.out));
  int points_one = 0;
  for (const auto& p : f.clicks_data.cameras.at("cam1").points) points_one += p.has_value();
  bool named = false;
  for (const auto& c : j["cameras"]) {
    if (c["name"] == "cam1") {
      EXPECT_GT(c["points"].get<int>(), points_one);  // both placements' points
    }
    for (const auto& s : c["suspects"]) named = named || (c["name"] == "cam0" && s["clicks"] == clicks_b && s["index"] == idx);
  }
  EXPECT_TRUE(named) << j.dump();
  EXPECT_NE(r.err.find(clicks_b + ": cam0: points[" + std::to_string(idx) + "]"), std::string::npos) << r.err;
  // where the second box stood, against its file (here: on its mark)
  ASSERT_EQ(j["placements"].size(), 1u);
  EXPECT_EQ(j["placements"][0]["clicks"], clicks_b);
  EXPECT_LT(std::abs(j["placements"][0]["dx_mm"].get<double>()), 0.5);
  EXPECT_LT(std::abs(j["placements"][0]["yaw_deg"].get<double>()), 0.3);
  r = Exec("calibrate" + both + " --box " + box_b + " --out " + f.out);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("one --box per --clicks"), std::string::npos) << r.err;
}

TEST(CliCalibrate, BadInputExitsTwoNamingFileAndField) {
  const auto dir = mt::testing::TempDir();
  CalFiles f = WriteSimulatedClicks(dir);
  // too few points in one camera, and nothing else to go on
  for (auto& [name, cc] : f.clicks_data.cameras) {
    cc.reflections.clear();
    cc.display_corners.clear();
  }
  auto keep_only = [&](int n) {
    int kept = 0;
    for (auto& p : f.clicks_data.cameras.at("cam2").points)
      if (p && ++kept > n) p.reset();
    mt::WriteClicksFile(f.clicks, f.clicks_data);
  };
  keep_only(8);
  CmdResult r = Exec("calibrate --method non-coplanar --box " + f.box + " --clicks " + f.clicks + " --out " + f.out);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "mirrortrack: " + f.clicks + ": cameras.cam2: the non-coplanar method needs at least 11 points, got 8\n");
  keep_only(4);  // four marks of one face: the coplanar method would need five
  r = Exec("calibrate --box " + f.box + " --clicks " + f.clicks + " --out " + f.out);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "mirrortrack: " + f.clicks + ": cameras.cam2: the coplanar method needs at least 5 points, got 4\n");
  // coplanar points for the non-coplanar method: a box of marks on one face only
  mt::CalibrationBox flat = mt::ReadBoxFile(f.box);
  for (auto& p : flat.points_in_display) p.y = 100;
  mt::WriteBoxFile(f.box, flat);
  r = Exec("calibrate --method non-coplanar --box " + f.box + " --clicks " + f.clicks + " --out " + f.out);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("coplanar"), std::string::npos) << r.err;
  // a non-finite number
  mt::WriteFileAtomic(f.clicks, R"({"box": "box48", "cameras": {"cam0": {"image_size": [640, 480], "points": [[1, 1e999]]}}})");
  r = Exec("calibrate --box " + f.box + " --clicks " + f.clicks + " --out " + f.out);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "mirrortrack: " + f.clicks + ": number out of range (non-finite values are not allowed)\n");
  // a missing file
  r = Exec("calibrate --box " + (dir / "nope.json").string() + " --clicks " + f.clicks + " --out " + f.out);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("nope.json: cannot read"), std::string::npos) << r.err;
}

}  // namespace

// ---------------------------------------------------------------- sessions

namespace {

// A broken session file is bad input for any command that opens the session;
// `gui` opens it before any window, so no display is needed for this.
TEST(CliSession, BrokenSessionFilesExitTwoNamingFileAndField) {
  const auto dir = mt::testing::TempDir() / "s";
  ASSERT_EQ(Exec("simulate --out " + dir.string() + " --frames 2").code, 0);
  const std::string cal = (dir / "calibration.yaml").string();
  const std::string good_cal = mt::ReadTextFile(cal);
  std::string bad = good_cal;
  bad.replace(bad.find("image_width"), 11, "image_wide");
  mt::WriteFileAtomic(cal, bad);
  CmdResult r = Exec("gui " + dir.string() + " --seconds 1");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "mirrortrack: " + cal + ": cam0.image_width: missing\n");
  mt::WriteFileAtomic(cal, good_cal);
  const std::string gt = (dir / "groundtruth.csv").string();
  mt::WriteFileAtomic(gt, "frame,id,x_mm,y_mm,z_mm,yaw_deg,pitch_deg,touching\n0,0,1,2,3,4,5,maybe\n");
  r = Exec("gui " + dir.string() + " --seconds 1");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "mirrortrack: " + gt + ": line 2: touching: expected 0 or 1, got 'maybe'\n");
  mt::WriteFileAtomic((dir / "session.json").string(), R"({"kind": "mirror", "frames": "many", "cameras": ["cam0"]})");
  r = Exec("gui " + dir.string() + " --seconds 1");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "mirrortrack: " + (dir / "session.json").string() + ": frames: expected an integer\n");
}

}  // namespace

namespace {

TEST(CliRecord, ACameraThatDoesNotOpenIsBadInputNamingTheDevice) {
  const auto dir = mt::testing::TempDir() / "rec";
  const CmdResult r = Exec("record --devices 97 --out " + dir.string() + " --seconds 1");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "mirrortrack: /dev/video97: no such camera device\n");
  EXPECT_FALSE(std::filesystem::exists(dir / "session.json"));
}

}  // namespace

namespace {

TEST(CliHand, TracksADepthSessionThroughBadFramesAndScoresIt) {
  const auto dir = mt::testing::TempDir() / "d";
  ASSERT_EQ(Exec("simulate --kind depth --out " + dir.string() + " --frames 20 --seed 3").code, 0);
  // One frame gone, one corrupt: the tracker says so and goes on.
  std::filesystem::remove(dir / "depth" / "000005.png");
  mt::testing::WriteText(dir / "depth" / "000009.png", "not a png");
  const std::string out = (dir / "fingertips.csv").string();
  const CmdResult r = Exec("hand " + dir.string() + " --out " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("frame 5: missing"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("frame 9: unreadable"), std::string::npos) << r.err;
  const auto j = nlohmann::json::parse(LastLine(r.out));
  EXPECT_EQ(j["frames_missing"], 2);
  EXPECT_GE(j["groundtruth"]["found_within_10px"].get<double>(), 0.95);
  EXPECT_GE(j["groundtruth"]["named_right"].get<double>(), 0.95);
  // The file per the spec, every row a named finger of a tracked frame.
  const auto rows = mt::ReadCsvRows<mt::FingertipRow>(out);
  EXPECT_EQ(static_cast<int>(rows.size()), j["tips"].get<int>());
  for (const auto& row : rows) {
    EXPECT_NE(row.frame, 5);
    EXPECT_NE(row.frame, 9);
    EXPECT_GT(row.z_mm, 300);
  }
}

TEST(CliHand, BadInputExitsTwo) {
  const auto dir = mt::testing::TempDir();
  ASSERT_EQ(Exec("simulate --out " + (dir / "m").string() + " --frames 1").code, 0);
  CmdResult r = Exec("hand " + (dir / "m").string() + " --out " + (dir / "f.csv").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("session.json: kind: expected a depth session"), std::string::npos) << r.err;
  mt::testing::WriteText(dir / "s.yaml", "%YAML:1.0\n---\nhand:\n   depth_band_mm: -3\n");
  ASSERT_EQ(Exec("simulate --kind depth --out " + (dir / "d").string() + " --frames 1").code, 0);
  r = Exec("hand " + (dir / "d").string() + " --out " + (dir / "f.csv").string() + " --settings " + (dir / "s.yaml").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("s.yaml: hand.depth_band_mm: must lie in"), std::string::npos) << r.err;
  EXPECT_EQ(Exec("hand " + (dir / "d").string()).code, 2);  // --out is required
  r = Exec("hand --out " + (dir / "f.csv").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("give a depth session directory, or --live"), std::string::npos) << r.err;
}

TEST(CliHand, LiveWithoutACameraSaysSo) {
  // No depth camera on a build machine: one clear line, exit 2, no file.
  const auto dir = mt::testing::TempDir();
  // OpenNI2 unloads its drivers at exit: their allocations show up as leaks
  // of an "<unknown module>" that no suppression by library can name.
  const CmdResult r = Exec("hand --live --seconds 1 --out " + (dir / "f.csv").string(), "LSAN_OPTIONS=detect_leaks=0");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(r.err.find("openni2:any: no depth camera") != std::string::npos ||
              r.err.find("openni2:any: this build has no OpenNI2") != std::string::npos)
      << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "f.csv"));
}

}  // namespace

namespace {

TEST(CliTrack, ASessionWithACorruptAndAMissingFrameIsTrackedToItsEnd) {
  const auto dir = mt::testing::TempDir() / "s";
  ASSERT_EQ(Exec("simulate --out " + dir.string() + " --frames 30 --seed 5").code, 0);
  std::filesystem::remove(dir / "cam1" / "000010.png");
  mt::testing::WriteText(dir / "cam2" / "000020.png", "garbage");
  const std::string out = (dir / "tracks.csv").string(), det = (dir / "detections.csv").string();
  const CmdResult r = Exec("track " + dir.string() + " --out " + out + " --detections " + det);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("frame 10: cam1: missing"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("frame 20: cam2: unreadable"), std::string::npos) << r.err;
  const auto j = nlohmann::json::parse(LastLine(r.out));
  EXPECT_EQ(j["frames"], 30);
  EXPECT_EQ(j["frames_with_problems"], 2);
  for (const auto& row : mt::ReadCsvRows<mt::TrackRow>(out)) EXPECT_TRUE(row.state == "touch" || row.state == "hover");
  for (const auto& row : mt::ReadCsvRows<mt::DetectionRow>(det)) {
    EXPECT_FALSE(row.frame == 10 && row.camera == "cam1");
    EXPECT_FALSE(row.frame == 20 && row.camera == "cam2");
  }
}

TEST(CliTrack, TheTouchThresholdIsASetting) {
  // The same tracks with the spec's 3 mm and with a settings file raising
  // the touch threshold above every height this session's fingers hover at:
  // hover rows become touch rows, the tracks stay the same.
  const auto dir = mt::testing::TempDir() / "s";
  ASSERT_EQ(Exec("simulate --out " + dir.string() + " --frames 60 --seed 2").code, 0);
  mt::testing::WriteText(dir / "touch.yaml", "%YAML:1.0\n---\ntracker:\n   touch_mm: 50\n");
  const std::string plain = (dir / "plain.csv").string(), raised = (dir / "raised.csv").string();
  ASSERT_EQ(Exec("track " + dir.string() + " --oracle-views 0.5 --out " + plain).code, 0);
  const CmdResult r = Exec("track " + dir.string() + " --oracle-views 0.5 --out " + raised + " --settings " +
                           (dir / "touch.yaml").string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto a = mt::ReadCsvRows<mt::TrackRow>(plain), b = mt::ReadCsvRows<mt::TrackRow>(raised);
  ASSERT_EQ(a.size(), b.size());
  int hover = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].id, b[i].id);
    EXPECT_EQ(b[i].state, "touch");
    hover += a[i].state == "hover";
  }
  EXPECT_GT(hover, 0);
  // A threshold out of range names file and field.
  mt::testing::WriteText(dir / "bad.yaml", "%YAML:1.0\n---\ntracker:\n   touch_mm: -2\n");
  const CmdResult bad = Exec("track " + dir.string() + " --out " + raised + " --settings " + (dir / "bad.yaml").string());
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("bad.yaml: tracker.touch_mm"), std::string::npos) << bad.err;
}

TEST(CliTrack, ABrokenCalibrationExitsTwoNamingIt) {
  const auto dir = mt::testing::TempDir();
  ASSERT_EQ(Exec("simulate --out " + (dir / "s").string() + " --frames 2").code, 0);
  mt::testing::WriteText(dir / "bad.yaml", "%YAML:1.0\n---\ncameras: [ \"cam0\" ]\ncam0:\n   image_width: 640\n");
  const CmdResult r = Exec("track " + (dir / "s").string() + " --out " + (dir / "t.csv").string() + " --calibration " +
                           (dir / "bad.yaml").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("bad.yaml"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "t.csv"));
  EXPECT_EQ(Exec("track " + (dir / "s").string() + " --out " + (dir / "t.csv").string() + " --tuio nowhere:port").code, 2);
}

// Simulates a session, runs `eval` on it and holds its summary to floors.
struct EvalFloors {
  double recall, precision, rms_3d_mm, touch_accuracy;
  int id_switches;
};
void ExpectEvalOfSimulated(const std::string& name, const std::string& simulate_args, const std::string& eval_args,
                           const EvalFloors& floors) {
  const auto dir = mt::testing::TempDir() / name;
  ASSERT_EQ(Exec("simulate --out " + dir.string() + " " + simulate_args).code, 0);
  const CmdResult r = Exec("eval " + dir.string() + eval_args);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(LastLine(r.out));
  EXPECT_GE(j["recall"].get<double>(), floors.recall);
  EXPECT_GE(j["precision"].get<double>(), floors.precision);
  EXPECT_LE(j["rms_3d_mm"].get<double>(), floors.rms_3d_mm);
  EXPECT_GE(j["touch_accuracy"].get<double>(), floors.touch_accuracy);
  EXPECT_LE(j["id_switches"].get<int>(), floors.id_switches);
  EXPECT_EQ(j["id_switch_events"].size(), j["id_switches"].get<size_t>()) << "each switch named";
}

TEST(CliEval, TheWholeTrackerOnThreeHandsHoldsItsMeasuredLevel) {
  // End to end with our 2D detector, as a floor that catches a regression
  // (README: seed 6, 3 hands, 90 frames: recall 0.98, precision 0.91,
  // 1.8 mm, no switch; precision was 0.81 before the tracker stopped carrying
  // on brief ghosts by prediction, 0.78 before the detector dropped the
  // round ends of fists and palms).
  ExpectEvalOfSimulated("s3", "--frames 90 --seed 6 --hands 3", "", {0.95, 0.88, 2.0, 0.98, 1});
}

TEST(CliEval, ScoresThe2dDetectorAndSaysWhereEachMissedTipWasLost) {
  const auto dir = mt::testing::TempDir() / "s2d";
  ASSERT_EQ(Exec("simulate --out " + dir.string() + " --frames 40 --seed 3 --hands 2").code, 0);
  const CmdResult r = Exec("eval " + dir.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto d = nlohmann::json::parse(LastLine(r.out)).at("detections_2d");
  const int tips = d.at("tips"), matched = d.at("matched"), detections = d.at("detections");
  ASSERT_GT(tips, 100);
  EXPECT_DOUBLE_EQ(d.at("recall").get<double>(), static_cast<double>(matched) / tips);
  EXPECT_DOUBLE_EQ(d.at("precision").get<double>(), static_cast<double>(matched) / detections);
  // Measured recall 0.75, precision 0.63, median 1.12 px on this session
  // (round 28; short, so the background's first frames weigh): a floor under it.
  EXPECT_GE(d.at("recall").get<double>(), 0.68);
  EXPECT_GE(d.at("precision").get<double>(), 0.56);
  EXPECT_LE(d.at("median_error_px").get<double>(), 1.5);
  int per_camera = 0;
  for (const auto& [name, c] : d.at("cameras").items()) per_camera += c.at("tips").get<int>();
  EXPECT_EQ(per_camera, tips);
  // Every missed tip is named once, by the stage it was lost at.
  int missed = 0;
  for (const auto& [stage, n] : d.at("missed_by_stage").items()) {
    EXPECT_TRUE(stage == "no window" || stage == "dropped" || stage == "tip off target" || stage.rfind("window: ", 0) == 0)
        << stage;
    missed += n.get<int>();
  }
  EXPECT_EQ(missed, tips - matched);
  // The ground truth's own 2D tips (--oracle-views) leave no detector to score.
  const CmdResult o = Exec("eval " + dir.string() + " --oracle-views 0.5");
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_FALSE(nlohmann::json::parse(LastLine(o.out)).contains("detections_2d"));
}

TEST(CliEval, The3dStagesOnGroundTruthViewsOfTwoHands) {
  // The 2D detector is not good enough yet (README); with the ground truth's
  // 2D tips the 3D stages alone are measured through the real command. Two
  // hands meet the issue's targets; three hands do not yet (ghosts from two
  // single-view tips, id switches: README).
  ExpectEvalOfSimulated("s", "--frames 150 --seed 6 --hands 2", " --oracle-views 0.5", {0.97, 0.97, 2.0, 0.98, 1});
}

TEST(CliTrack, OscdumpReceivesTuioBundles) {
  if (std::system("command -v oscdump >/dev/null 2>&1") != 0) GTEST_SKIP() << "liblo-tools (oscdump) not installed";
  const auto dir = mt::testing::TempDir();
  ASSERT_EQ(Exec("simulate --out " + (dir / "s").string() + " --frames 15 --seed 2").code, 0);
  const int port = 20000 + static_cast<int>(::getpid() % 20000);
  const std::string dump = (dir / "osc.txt").string();
  std::system(("(timeout 8 stdbuf -oL oscdump " + std::to_string(port) + " > " + dump + " 2>&1 &)").c_str());
  ::usleep(500000);
  const CmdResult r = Exec("track " + (dir / "s").string() + " --out " + (dir / "t.csv").string() + " --oracle-views 0.3 --tuio 127.0.0.1:" +
                           std::to_string(port));
  ASSERT_EQ(r.code, 0) << r.err;
  ::usleep(500000);
  std::ifstream in(dump);
  std::string line;
  int source = 0, alive = 0, set2 = 0, set3 = 0, fseq = 0;
  while (std::getline(in, line)) {
    source += line.find("/tuio/2Dcur ss \"source\" \"mirrortrack@") != std::string::npos;
    alive += line.find("/tuio/2Dcur s") != std::string::npos && line.find("\"alive\"") != std::string::npos;
    set2 += line.find("/tuio/2Dcur sifffff \"set\"") != std::string::npos;
    set3 += line.find("/tuio/3Dcur sifffffff \"set\"") != std::string::npos;
    fseq += line.find("/tuio/2Dcur si \"fseq\"") != std::string::npos;
  }
  std::system(("pkill -f 'oscdump " + std::to_string(port) + "' >/dev/null 2>&1").c_str());
  EXPECT_GE(source, 10);
  EXPECT_GE(alive, 10);
  EXPECT_GE(fseq, 10);
  EXPECT_GE(set2, 10);
  EXPECT_GE(set3, 10);
}

}  // namespace

namespace {

TEST(CliBench, TimesTheTrackerAndItsBaselinesInOneRun) {
  const CmdResult r = Exec("bench --frames 4 --seconds 0.2");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(LastLine(r.out));
  for (const char* k : {"multires_fps", "fullres_fps", "opencv_fps", "multires_p50_ms", "multires_p99_ms", "hand_fps_320x240"})
    EXPECT_GT(j[k].get<double>(), 0) << k;
  EXPECT_EQ(j["cameras"], 3);
  EXPECT_EQ(j["width"], 640);
  EXPECT_EQ(j["height"], 480);
  EXPECT_LE(j["multires_p50_ms"].get<double>(), j["multires_p99_ms"].get<double>());
  // Which kernel paths ran: the CPU's, or the baseline when asked for.
  ASSERT_TRUE(j.contains("cpu_paths"));
  EXPECT_EQ(j["cpu_paths"]["avx2"].get<bool>(), mt::mirror::CpuHasAvx2());
  const CmdResult base = Exec("bench --frames 2 --seconds 0.1 --baseline-kernels");
  ASSERT_EQ(base.code, 0) << base.err;
  const auto jb = nlohmann::json::parse(LastLine(base.out));
  EXPECT_FALSE(jb["cpu_paths"]["avx2"].get<bool>());
  EXPECT_FALSE(jb["cpu_paths"]["ssse3"].get<bool>());
  EXPECT_GT(jb["multires_fps"].get<double>(), 0);
  EXPECT_EQ(Exec("bench --session /no/such/session").code, 2);
}

}  // namespace

TEST(CliTrain, WritesSettingsThatTrackReadsAndRefusesSessionsWithoutTruth) {
  const auto dir = mt::testing::TempDir();
  const std::string s = (dir / "s").string(), d = (dir / "d").string(), out = (dir / "trained.yaml").string();
  ASSERT_EQ(Exec("simulate --out " + s + " --frames 4 --seed 5").code, 0);
  ASSERT_EQ(Exec("simulate --kind depth --out " + d + " --frames 3").code, 0);
  CmdResult r = Exec("train " + s + " " + d + " --out " + out + " --rounds 1");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(LastLine(r.out));
  EXPECT_EQ(j["command"], "train");
  ASSERT_EQ(j["sessions"].size(), 2u);
  EXPECT_GE(j["sessions"][0]["score_after"].get<double>(), j["sessions"][0]["score_before"].get<double>());
  EXPECT_TRUE(j["sessions"][1].contains("named_after"));
  r = Exec("track " + s + " --out " + (dir / "tracks.csv").string() + " --settings " + out);
  EXPECT_EQ(r.code, 0) << r.err;
  std::filesystem::remove(dir / "s" / "groundtruth_cameras.csv");
  r = Exec("train " + s + " --out " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("groundtruth_cameras.csv"), std::string::npos) << r.err;
  EXPECT_EQ(Exec("train --out " + out).code, 2);  // no session
}
