#pragma once
// A live depth + colour camera through OpenNI2 (Kinect, Xtion, PrimeSense,
// Orbbec ...), when the build found Debian's libopenni2-dev. Depth is
// registered to colour by the device when it can; frames come as the
// tracker's DepthFrame (colour BGR, depth 16-bit in depth_units_mm()).

#include <memory>
#include <string>

#include "engine/io/session.h"

namespace mt {

class DepthCamera {
 public:
  virtual ~DepthCamera() = default;
  // The next frame pair; an empty depth (with `error`) on a timeout or a
  // camera that stopped.
  virtual DepthFrame Read(int timeout_ms) = 0;
  virtual DepthIntrinsics intrinsics() const = 0;
  virtual double depth_units_mm() const = 0;
  virtual std::string description() const = 0;
};

// True when this build has OpenNI2.
bool DepthCamerasSupported();
// uri: a device URI, or "" for the first one. Throws InputError
// ("openni2:<uri>") naming what failed: not built with OpenNI2, no device,
// no depth stream.
std::unique_ptr<DepthCamera> OpenDepthCamera(const std::string& uri);

}  // namespace mt
