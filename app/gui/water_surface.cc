#include "app/gui/water_surface.h"

#include <algorithm>
#include <cmath>

namespace mt::gui {

WaterSurface::WaterSurface(int cells_x, int cells_y)
    : nx_(cells_x), ny_(cells_y), h_(static_cast<size_t>(cells_x) * cells_y, 0.0), prev_(h_) {}

void WaterSurface::Step(double dt_s) {
  // Cells are one unit; c = 12 cells/s, damping 1.5/s. Sub-steps keep c dt <= 0.5.
  const double c = 12.0, damping = 1.5;
  const int steps = std::max(1, static_cast<int>(std::ceil(dt_s * c / 0.5)));
  const double dt = dt_s / steps, k = c * c * dt * dt;
  std::vector<double> next(h_.size());
  for (int s = 0; s < steps; ++s) {
    for (int y = 0; y < ny_; ++y)
      for (int x = 0; x < nx_; ++x) {
        const size_t i = static_cast<size_t>(y) * nx_ + x;
        // Fixed rim: the surface ends at its edges.
        if (x == 0 || y == 0 || x == nx_ - 1 || y == ny_ - 1) {
          next[i] = 0;
          continue;
        }
        const double lap = h_[i - 1] + h_[i + 1] + h_[i - nx_] + h_[i + nx_] - 4 * h_[i];
        next[i] = (2 * h_[i] - (1 - 0.5 * damping * dt) * prev_[i] + k * lap) / (1 + 0.5 * damping * dt);
      }
    prev_.swap(h_);
    h_.swap(next);
  }
}

void WaterSurface::Drop(double x01, double y01, double amplitude_mm) {
  const double cx = x01 * (nx_ - 1), cy = y01 * (ny_ - 1), r = 2.0;
  for (int y = 1; y + 1 < ny_; ++y)
    for (int x = 1; x + 1 < nx_; ++x) {
      const double d2 = (x - cx) * (x - cx) + (y - cy) * (y - cy);
      if (d2 > 9 * r * r) continue;
      h_[static_cast<size_t>(y) * nx_ + x] -= amplitude_mm * std::exp(-d2 / (2 * r * r));
    }
}

double WaterSurface::MaxAbsHeight() const {
  double m = 0;
  for (double v : h_) m = std::max(m, std::abs(v));
  return m;
}

}  // namespace mt::gui
