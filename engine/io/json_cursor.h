#pragma once
// Validated reading of JSON files: every access knows the file and the path
// to the field, so an error reads
//   clicks.json: cameras.cam1.points[3]: expected [u, v] or null

#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

namespace mt {

class JsonCursor {
 public:
  JsonCursor(const nlohmann::json& j, std::string file, std::string path = "")
      : j_(&j), file_(std::move(file)), path_(std::move(path)) {}

  // Parses a whole file; throws InputError on I/O or syntax errors (with line).
  static nlohmann::json ParseFile(const std::string& file);
  static nlohmann::json ParseText(const std::string& text, const std::string& file);

  const nlohmann::json& json() const { return *j_; }
  const std::string& path() const { return path_; }
  const std::string& file() const { return file_; }

  bool IsNull() const { return j_->is_null(); }
  bool Has(std::string_view key) const;
  JsonCursor Get(std::string_view key) const;   // required member of an object
  JsonCursor At(size_t i) const;                // element of an array
  size_t Size() const;                          // array length (must be an array)

  double Number() const;   // finite number
  int Int() const;         // integer
  std::string String() const;
  cv::Point2d Point2() const;  // [u, v]
  cv::Point3d Point3() const;  // [x, y, z]
  std::optional<cv::Point2d> Point2OrNull(const char* what = "expected [u, v] or null") const;

  [[noreturn]] void Fail(const std::string& what) const;

 private:
  const nlohmann::json* j_;
  std::string file_;
  std::string path_;
};

}  // namespace mt
