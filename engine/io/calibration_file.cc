#include "engine/io/calibration_file.h"

#include <cmath>

#include <opencv2/core/persistence.hpp>

#include "engine/core/error.h"
#include "engine/io/atomic_file.h"

namespace mt {

const CameraCalibration* Calibration::Find(const std::string& name) const {
  for (const auto& c : cameras)
    if (c.model.name == name) return &c;
  return nullptr;
}

namespace {

cv::Mat ReadMatrix(const cv::FileNode& node, const std::string& file, const std::string& where, int rows, int cols,
                   bool allow_transposed = false) {
  if (node.empty()) throw InputError(file, where, "missing");
  cv::Mat m;
  try {
    node >> m;
  } catch (const cv::Exception&) {
    throw InputError(file, where, "expected an !!opencv-matrix");
  }
  if (m.empty()) throw InputError(file, where, "expected an !!opencv-matrix");
  if (allow_transposed && m.rows == cols && m.cols == rows) m = m.t();
  if (m.rows != rows || m.cols != cols)
    throw InputError(file, where, "expected a " + std::to_string(rows) + "x" + std::to_string(cols) + " matrix, got " +
                                      std::to_string(m.rows) + "x" + std::to_string(m.cols));
  m.convertTo(m, CV_64F);
  for (int r = 0; r < m.rows; ++r)
    for (int c = 0; c < m.cols; ++c)
      if (!std::isfinite(m.at<double>(r, c))) throw InputError(file, where, "non-finite value");
  return m;
}

double ReadNumber(const cv::FileNode& node, const std::string& file, const std::string& where) {
  if (node.empty()) throw InputError(file, where, "missing");
  if (!node.isReal() && !node.isInt()) throw InputError(file, where, "expected a number");
  const double v = static_cast<double>(node);
  if (!std::isfinite(v)) throw InputError(file, where, "non-finite value");
  return v;
}

}  // namespace

Calibration ReadCalibrationFile(const std::string& path) {
  cv::FileStorage fs;
  try {
    if (!fs.open(path, cv::FileStorage::READ)) throw InputError(path, "", "cannot open");
  } catch (const cv::Exception& e) {
    throw InputError(path, "", "not a valid OpenCV YAML/XML file");
  }
  Calibration cal;
  cv::FileNode names = fs["cameras"];
  if (names.empty() || !names.isSeq() || names.size() == 0) throw InputError(path, "cameras", "expected a list of camera names");
  for (size_t i = 0; i < names.size(); ++i) {
    const cv::FileNode nn = names[static_cast<int>(i)];
    if (!nn.isString()) throw InputError(path, "cameras[" + std::to_string(i) + "]", "expected a string");
    const std::string name = static_cast<std::string>(nn);
    const cv::FileNode cam = fs[name];
    if (cam.empty() || !cam.isMap()) throw InputError(path, name, "missing camera section");
    CameraCalibration cc;
    cc.model.name = name;
    const int w = static_cast<int>(ReadNumber(cam["image_width"], path, name + ".image_width"));
    const int h = static_cast<int>(ReadNumber(cam["image_height"], path, name + ".image_height"));
    if (w <= 0 || h <= 0) throw InputError(path, name + ".image_width", "image size must be positive");
    cc.model.image_size = {w, h};
    cv::Mat K = ReadMatrix(cam["camera_matrix"], path, name + ".camera_matrix", 3, 3);
    if (K.at<double>(0, 0) <= 0 || K.at<double>(1, 1) <= 0)
      throw InputError(path, name + ".camera_matrix", "focal lengths must be positive");
    cc.model.camera_matrix = cv::Matx33d(K);
    cv::Mat D = ReadMatrix(cam["distortion_coefficients"], path, name + ".distortion_coefficients", 1, 5, true);
    cc.model.distortion = cv::Vec<double, 5>(D.ptr<double>());
    cv::Mat R = ReadMatrix(cam["R"], path, name + ".R", 3, 3);
    cv::Matx33d Rm(R);
    if (cv::norm(Rm.t() * Rm - cv::Matx33d::eye()) > 1e-6 || cv::determinant(Rm) <= 0)
      throw InputError(path, name + ".R", "not a rotation matrix");
    cc.model.cam_from_display_R = Rm;
    cv::Mat t = ReadMatrix(cam["t"], path, name + ".t", 3, 1, true);
    cc.model.cam_from_display_t = cv::Vec3d(t.ptr<double>());
    if (!cam["reprojection_rms_px"].empty())
      cc.reprojection_rms_px = ReadNumber(cam["reprojection_rms_px"], path, name + ".reprojection_rms_px");
    const cv::FileNode ts = cam["tsai"];
    if (!ts.empty()) {
      TsaiSection s;
      const std::string p = name + ".tsai.";
      s.f = ReadNumber(ts["f"], path, p + "f");
      s.kappa1 = ReadNumber(ts["kappa1"], path, p + "kappa1");
      s.sx = ReadNumber(ts["sx"], path, p + "sx");
      s.cx_px = ReadNumber(ts["cx_px"], path, p + "cx_px");
      s.cy_px = ReadNumber(ts["cy_px"], path, p + "cy_px");
      s.dx_mm = ReadNumber(ts["dx_mm"], path, p + "dx_mm");
      s.dy_mm = ReadNumber(ts["dy_mm"], path, p + "dy_mm");
      cc.tsai = s;
    }
    cal.cameras.push_back(std::move(cc));
  }
  const cv::FileNode d = fs["display"];
  if (!d.empty()) {
    cal.display.width_mm = ReadNumber(d["width_mm"], path, "display.width_mm");
    cal.display.height_mm = ReadNumber(d["height_mm"], path, "display.height_mm");
    if (cal.display.width_mm <= 0 || cal.display.height_mm <= 0)
      throw InputError(path, "display", "size must be positive");
  }
  return cal;
}

std::string CalibrationToYaml(const Calibration& cal) {
  cv::FileStorage fs(".yaml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_YAML);
  fs << "cameras" << "[";
  for (const auto& c : cal.cameras) fs << c.model.name;
  fs << "]";
  for (const auto& c : cal.cameras) {
    fs << c.model.name << "{";
    fs << "image_width" << c.model.image_size.width;
    fs << "image_height" << c.model.image_size.height;
    fs << "camera_matrix" << cv::Mat(c.model.camera_matrix);
    fs << "distortion_coefficients" << cv::Mat(c.model.distortion).t();
    fs << "R" << cv::Mat(c.model.cam_from_display_R);
    fs << "t" << cv::Mat(c.model.cam_from_display_t);
    if (c.reprojection_rms_px) fs << "reprojection_rms_px" << *c.reprojection_rms_px;
    if (c.tsai) {
      const auto& s = *c.tsai;
      fs << "tsai" << "{" << "f" << s.f << "kappa1" << s.kappa1 << "sx" << s.sx << "cx_px" << s.cx_px << "cy_px"
         << s.cy_px << "dx_mm" << s.dx_mm << "dy_mm" << s.dy_mm << "}";
    }
    fs << "}";
  }
  fs << "display" << "{" << "width_mm" << cal.display.width_mm << "height_mm" << cal.display.height_mm << "}";
  return fs.releaseAndGetString();
}

void WriteCalibrationFile(const std::string& path, const Calibration& cal) {
  WriteFileAtomic(path, CalibrationToYaml(cal));
}

}  // namespace mt
