#pragma once
// TUIO 1.1 over OSC/UDP (liblo): each frame one bundle of /tuio/2Dcur
// ("source", "alive", one "set" per cursor: s x y X Y m, "fseq") and one of
// /tuio/3Dcur (the same with the height: s x y z X Y Z m). Positions are
// normalised to the display (x right, y down from its top-left corner, as
// TUIO clients expect; z by the highest hover), velocities in those units per
// second, m the motion acceleration.

#include <string>
#include <vector>

#include "engine/core/display.h"

namespace mt {

struct TuioCursor {
  int session_id = 0;
  double x_mm = 0, y_mm = 0, z_mm = 0;           // display frame
  double vx_mm_s = 0, vy_mm_s = 0, vz_mm_s = 0;
  double acceleration_mm_s2 = 0;                  // magnitude
};

class TuioSender {
 public:
  // target "HOST:PORT" (default port 3333). Throws InputError("--tuio", ...) on a bad address.
  TuioSender(const std::string& target, DisplayGeometry display, double z_range_mm = 60,
             std::string source = "mirrortrack");
  ~TuioSender();
  TuioSender(const TuioSender&) = delete;
  TuioSender& operator=(const TuioSender&) = delete;
  // Sends this frame's two bundles; false (with a reason) when sending failed.
  bool Send(int frame, const std::vector<TuioCursor>& cursors, std::string* error = nullptr);

 private:
  void* address_ = nullptr;  // lo_address
  DisplayGeometry display_;
  double z_range_mm_;
  std::string source_;
};

}  // namespace mt
