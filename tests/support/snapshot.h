#pragma once
// Snapshot comparison: an image rendered now against a stored PNG, within a
// tolerance that absorbs rasteriser rounding but not a changed view. On
// failure the actual image and an amplified difference are written next to
// the build (snapshot_failures/NAME.actual.png, NAME.diff.png).

#include <filesystem>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <gtest/gtest.h>

namespace mt::testing {

struct SnapshotTolerance {
  double mean_abs_dn = 1.0;          // mean |difference| over all channels, 8-bit DN
  double changed_fraction = 0.005;   // share of pixels that may differ by more than changed_dn
  int changed_dn = 40;
};

inline ::testing::AssertionResult MatchesSnapshot(const cv::Mat& actual, const std::string& golden_path,
                                                  const std::string& name, SnapshotTolerance tol = {}) {
  const auto fail_dir = std::filesystem::path(MT_BINARY_DIR) / "snapshot_failures";
  auto save = [&](const cv::Mat& diff) {
    std::filesystem::create_directories(fail_dir);
    cv::imwrite((fail_dir / (name + ".actual.png")).string(), actual);
    if (!diff.empty()) cv::imwrite((fail_dir / (name + ".diff.png")).string(), diff);
  };
  const cv::Mat golden = cv::imread(golden_path, cv::IMREAD_COLOR);
  if (golden.empty()) {
    save({});
    return ::testing::AssertionFailure() << "no stored image " << golden_path << "; actual written to " << fail_dir;
  }
  if (golden.size() != actual.size() || golden.type() != actual.type()) {
    save({});
    return ::testing::AssertionFailure() << name << ": size " << actual.size() << " vs stored " << golden.size();
  }
  cv::Mat diff;
  cv::absdiff(actual, golden, diff);
  const double mean = cv::mean(diff).val[0] + cv::mean(diff).val[1] + cv::mean(diff).val[2];
  cv::Mat maxc;
  cv::Mat ch[3];
  cv::split(diff, ch);
  maxc = cv::max(ch[0], cv::max(ch[1], ch[2]));
  const double changed = cv::countNonZero(maxc > tol.changed_dn) / static_cast<double>(maxc.total());
  if (mean / 3 > tol.mean_abs_dn || changed > tol.changed_fraction) {
    cv::Mat amplified;
    diff.convertTo(amplified, CV_8UC3, 8.0);
    save(amplified);
    return ::testing::AssertionFailure() << name << ": mean |diff| " << mean / 3 << " DN, " << changed * 100
                                         << "% of pixels changed; actual and diff in " << fail_dir;
  }
  return ::testing::AssertionSuccess();
}

}  // namespace mt::testing
