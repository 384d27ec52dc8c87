#pragma once
// Readers for Willson's Tsai-method v3.0b3 test files (shared/data/tsai_willson_v3.0b3):
// *_cd.dat: "xw yw zw Xf Yf" per line; *_cpcc.dat: 19 numbers, one per line,
// Ncx Nfx dx dy dpx dpy Cx Cy sx f kappa1 Tx Ty Tz Rx Ry Rz p1 p2.

#include <fstream>
#include <string>
#include <vector>

#include "engine/calib/tsai.h"

namespace mt::testing {

inline std::string WillsonPath(const std::string& file) {
  return std::string(MT_SHARED_DATA_DIR) + "/tsai_willson_v3.0b3/" + file;
}

inline std::vector<calib::TsaiPoint> ReadWillsonPoints(const std::string& file) {
  std::ifstream in(WillsonPath(file));
  std::vector<calib::TsaiPoint> pts;
  double x, y, z, u, v;
  while (in >> x >> y >> z >> u >> v) {
    calib::TsaiPoint p;
    p.world = {x, y, z};
    p.pixel = {u, v};
    p.sigma_px = 0.02;  // the generator's image noise
    pts.push_back(p);
  }
  return pts;
}

// Published parameters; skip_title for the ecal files' two title lines.
inline calib::TsaiCamera ReadWillsonCamera(const std::string& file, bool skip_title = false) {
  std::ifstream in(WillsonPath(file));
  if (skip_title) {
    std::string line;
    std::getline(in, line);
    std::getline(in, line);
  }
  double v[19] = {};
  for (double& x : v) in >> x;
  calib::TsaiCamera c;
  c.ncx = v[0];
  c.nfx = v[1];
  c.dx_mm = v[2];
  c.dy_mm = v[3];
  c.cx_px = v[6];
  c.cy_px = v[7];
  c.sx = v[8];
  c.f = v[9];
  c.kappa1 = v[10];
  c.tx_mm = v[11];
  c.ty_mm = v[12];
  c.tz_mm = v[13];
  c.rx_rad = v[14];
  c.ry_rad = v[15];
  c.rz_rad = v[16];
  return c;
}

// The camera constants Willson's programs were given: Ncx = Nfx = 576,
// dx = dy = 0.023 mm, nominal centre (258, 204).
inline calib::TsaiCamera WillsonConstants() {
  calib::TsaiCamera c;
  c.ncx = c.nfx = 576;
  c.dx_mm = c.dy_mm = 0.023;
  c.cx_px = 258;
  c.cy_px = 204;
  return c;
}

}  // namespace mt::testing
