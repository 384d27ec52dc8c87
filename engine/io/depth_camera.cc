#include "engine/io/depth_camera.h"

#include <chrono>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "engine/core/error.h"

#ifdef MT_WITH_OPENNI2
#include <OpenNI.h>
#endif

namespace mt {

#ifdef MT_WITH_OPENNI2

namespace {

// OpenNI2's messages come with tabs and newlines.
std::string LastError() {
  std::string e = openni::OpenNI::getExtendedError();
  for (char& c : e)
    if (c == '\t' || c == '\n') c = ' ';
  while (!e.empty() && e.back() == ' ') e.pop_back();
  while (!e.empty() && e.front() == ' ') e.erase(e.begin());
  return e;
}

class OpenNiCamera : public DepthCamera {
 public:
  explicit OpenNiCamera(const std::string& uri) : name_("openni2:" + (uri.empty() ? std::string("any") : uri)) {
    if (openni::OpenNI::initialize() != openni::STATUS_OK)
      throw InputError(name_, "", "OpenNI2 does not start: " + LastError());
    if (device_.open(uri.empty() ? openni::ANY_DEVICE : uri.c_str()) != openni::STATUS_OK) {
      std::string why = LastError();
      openni::OpenNI::shutdown();
      throw InputError(name_, "", "no depth camera: " + why);
    }
    if (depth_.create(device_, openni::SENSOR_DEPTH) != openni::STATUS_OK) Fail("no depth stream");
    if (device_.hasSensor(openni::SENSOR_COLOR) && color_.create(device_, openni::SENSOR_COLOR) == openni::STATUS_OK) {
      has_color_ = true;
      if (device_.isImageRegistrationModeSupported(openni::IMAGE_REGISTRATION_DEPTH_TO_COLOR))
        device_.setImageRegistrationMode(openni::IMAGE_REGISTRATION_DEPTH_TO_COLOR);
      device_.setDepthColorSyncEnabled(true);
    }
    if (depth_.start() != openni::STATUS_OK) Fail("depth stream does not start");
    if (has_color_ && color_.start() != openni::STATUS_OK) has_color_ = false;
    const openni::VideoMode mode = depth_.getVideoMode();
    units_mm_ = mode.getPixelFormat() == openni::PIXEL_FORMAT_DEPTH_100_UM ? 0.1 : 1.0;
    // Pinhole intrinsics from the stream's fields of view (radians).
    const double w = mode.getResolutionX(), h = mode.getResolutionY();
    intr_.fx = 0.5 * w / std::tan(0.5 * depth_.getHorizontalFieldOfView());
    intr_.fy = 0.5 * h / std::tan(0.5 * depth_.getVerticalFieldOfView());
    intr_.cx = 0.5 * (w - 1);
    intr_.cy = 0.5 * (h - 1);
  }
  ~OpenNiCamera() override {
    depth_.stop();
    if (has_color_) color_.stop();
    depth_.destroy();
    color_.destroy();
    device_.close();
    openni::OpenNI::shutdown();
  }

  DepthFrame Read(int timeout_ms) override {
    DepthFrame out;
    openni::VideoStream* streams[] = {&depth_};
    int ready = -1;
    if (openni::OpenNI::waitForAnyStream(streams, 1, &ready, timeout_ms) != openni::STATUS_OK) {
      out.error = "no depth frame within " + std::to_string(timeout_ms) + " ms";
      return out;
    }
    openni::VideoFrameRef f;
    if (depth_.readFrame(&f) != openni::STATUS_OK || !f.isValid()) {
      out.error = "camera stopped";
      return out;
    }
    cv::Mat(f.getHeight(), f.getWidth(), CV_16U, const_cast<void*>(f.getData()),
            static_cast<size_t>(f.getStrideInBytes()))
        .copyTo(out.depth);
    if (has_color_) {
      openni::VideoFrameRef c;
      if (color_.readFrame(&c) == openni::STATUS_OK && c.isValid() &&
          c.getVideoMode().getPixelFormat() == openni::PIXEL_FORMAT_RGB888) {
        cv::Mat rgb(c.getHeight(), c.getWidth(), CV_8UC3, const_cast<void*>(c.getData()),
                    static_cast<size_t>(c.getStrideInBytes()));
        cv::cvtColor(rgb, out.color, cv::COLOR_RGB2BGR);
        if (out.color.size() != out.depth.size()) cv::resize(out.color, out.color, out.depth.size());
      }
    }
    return out;
  }
  DepthIntrinsics intrinsics() const override { return intr_; }
  double depth_units_mm() const override { return units_mm_; }
  std::string description() const override { return name_; }

 private:
  [[noreturn]] void Fail(const std::string& what) {
    std::string why = LastError();
    device_.close();
    openni::OpenNI::shutdown();
    throw InputError(name_, "", what + (why.empty() ? "" : ": " + why));
  }
  std::string name_;
  openni::Device device_;
  openni::VideoStream depth_, color_;
  bool has_color_ = false;
  double units_mm_ = 1.0;
  DepthIntrinsics intr_;
};

}  // namespace

bool DepthCamerasSupported() { return true; }

std::unique_ptr<DepthCamera> OpenDepthCamera(const std::string& uri) { return std::make_unique<OpenNiCamera>(uri); }

#else

bool DepthCamerasSupported() { return false; }

std::unique_ptr<DepthCamera> OpenDepthCamera(const std::string& uri) {
  throw InputError("openni2:" + (uri.empty() ? std::string("any") : uri), "",
                   "this build has no OpenNI2 (install libopenni2-dev and rebuild); record a depth session instead");
}

#endif

}  // namespace mt
