#pragma once
// The touch-by-depth toy of the hand tracker: a water surface at a set depth
// in front of the depth camera. A fingertip that crosses it drops a ripple
// where it went through; the ripples follow the damped 2D wave equation.

#include <vector>

namespace mt::gui {

class WaterSurface {
 public:
  WaterSurface(int cells_x = 48, int cells_y = 36);
  // Explicit time step of u_tt = c^2 lap(u) - damping u_t (stable: c dt < cell / sqrt 2).
  void Step(double dt_s);
  // A drop at (x, y) in 0..1 of the surface, `amplitude` in mm.
  void Drop(double x01, double y01, double amplitude_mm);
  double Height(int ix, int iy) const { return h_[static_cast<size_t>(iy) * nx_ + ix]; }
  int cells_x() const { return nx_; }
  int cells_y() const { return ny_; }
  double MaxAbsHeight() const;

 private:
  int nx_, ny_;
  std::vector<double> h_, prev_;
};

}  // namespace mt::gui
