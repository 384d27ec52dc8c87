#pragma once
// The display: its active area lies in the glass plane z = 0 of the display
// frame, from (0,0) (bottom-left as the user sees it) to (width_mm, height_mm).

namespace mt {

struct DisplayGeometry {
  double width_mm = 520.0;   // active area, along display x
  double height_mm = 325.0;  // active area, along display y

  bool Contains(double x_mm, double y_mm, double margin_mm = 0.0) const {
    return x_mm >= -margin_mm && y_mm >= -margin_mm && x_mm <= width_mm + margin_mm &&
           y_mm <= height_mm + margin_mm;
  }
  bool operator==(const DisplayGeometry&) const = default;
};

}  // namespace mt
