#include "engine/hand/tip_score.h"

namespace mt::hand {

void TipScore::Add(const TipScore& o) {
  truths += o.truths, found += o.found, named_right += o.named_right, false_tips += o.false_tips, frames += o.frames;
  error_sum_px += o.error_sum_px;
}

TipScore ScoreTips(const std::vector<NamedTip>& tips, const std::vector<TrueTip>& truth, double match_px) {
  TipScore s;
  s.frames = 1;
  std::vector<char> used(tips.size(), 0);
  for (const auto& t : truth) {
    ++s.truths;
    int best = -1;
    double best_d = match_px;
    for (size_t i = 0; i < tips.size(); ++i) {
      const double d = cv::norm(tips[i].px - t.px);
      if (!used[i] && d <= best_d) best_d = d, best = static_cast<int>(i);
    }
    if (best < 0) continue;
    used[best] = 1;
    ++s.found;
    s.error_sum_px += best_d;
    s.named_right += tips[best].finger == t.finger;
  }
  for (char u : used) s.false_tips += !u;
  return s;
}

int FingerIndex(const std::string& name) {
  for (int f = 0; f < static_cast<int>(kFingers.size()); ++f)
    if (name == kFingers[f]) return f;
  return -1;
}

}  // namespace mt::hand
