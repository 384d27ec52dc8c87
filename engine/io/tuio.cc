#include "engine/io/tuio.h"

#include <cmath>

#include <lo/lo.h>
#include <unistd.h>

#include "engine/core/error.h"

namespace mt {

TuioSender::TuioSender(const std::string& target, DisplayGeometry display, double z_range_mm, std::string source)
    : display_(display), z_range_mm_(z_range_mm) {
  std::string host = target, port = "3333";
  if (const auto colon = target.rfind(':'); colon != std::string::npos) {
    host = target.substr(0, colon);
    port = target.substr(colon + 1);
  }
  if (host.empty() || port.empty() || port.find_first_not_of("0123456789") != std::string::npos)
    throw InputError("--tuio", "", "expected HOST:PORT, got '" + target + "'");
  address_ = lo_address_new(host.c_str(), port.c_str());
  if (!address_) throw InputError("--tuio", "", "cannot resolve '" + target + "'");
  char name[256] = "localhost";
  gethostname(name, sizeof name - 1);
  source_ = source + "@" + name;
}

TuioSender::~TuioSender() {
  if (address_) lo_address_free(static_cast<lo_address>(address_));
}

bool TuioSender::Send(int frame, const std::vector<TuioCursor>& cursors, std::string* error) {
  const double W = display_.width_mm, H = display_.height_mm;
  for (int profile = 0; profile < 2; ++profile) {
    const char* path = profile == 0 ? "/tuio/2Dcur" : "/tuio/3Dcur";
    lo_bundle b = lo_bundle_new(LO_TT_IMMEDIATE);
    lo_message src = lo_message_new();
    lo_message_add_string(src, "source");
    lo_message_add_string(src, source_.c_str());
    lo_bundle_add_message(b, path, src);
    lo_message alive = lo_message_new();
    lo_message_add_string(alive, "alive");
    for (const auto& c : cursors) lo_message_add_int32(alive, c.session_id);
    lo_bundle_add_message(b, path, alive);
    for (const auto& c : cursors) {
      lo_message set = lo_message_new();
      lo_message_add_string(set, "set");
      lo_message_add_int32(set, c.session_id);
      // TUIO's origin is the top-left corner, y down.
      lo_message_add_float(set, static_cast<float>(c.x_mm / W));
      lo_message_add_float(set, static_cast<float>(1.0 - c.y_mm / H));
      if (profile == 1) lo_message_add_float(set, static_cast<float>(c.z_mm / z_range_mm_));
      lo_message_add_float(set, static_cast<float>(c.vx_mm_s / W));
      lo_message_add_float(set, static_cast<float>(-c.vy_mm_s / H));
      if (profile == 1) lo_message_add_float(set, static_cast<float>(c.vz_mm_s / z_range_mm_));
      lo_message_add_float(set, static_cast<float>(c.acceleration_mm_s2 / std::max(W, H)));
      lo_bundle_add_message(b, path, set);
    }
    lo_message fseq = lo_message_new();
    lo_message_add_string(fseq, "fseq");
    lo_message_add_int32(fseq, frame);
    lo_bundle_add_message(b, path, fseq);
    const int sent = lo_send_bundle(static_cast<lo_address>(address_), b);
    lo_bundle_free_recursive(b);
    if (sent < 0) {
      if (error) *error = lo_address_errstr(static_cast<lo_address>(address_));
      return false;
    }
  }
  return true;
}

}  // namespace mt
