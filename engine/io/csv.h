#pragma once
// The CSV files of shared/spec (tracks, detections, fingertips, ground
// truth), read and written through one schema per row type. Readers check the
// header and every field, and name the file and line of the first problem.

#include <string>
#include <vector>

namespace mt {

// Ground truth of a mirror session, one row per fingertip per frame.
struct GroundTruthTipRow {
  int frame = 0;
  int id = 0;
  double x_mm = 0, y_mm = 0, z_mm = 0;  // fingertip point (nearest the glass), display frame
  double yaw_deg = 0, pitch_deg = 0;
  bool touching = false;
};

// Where a camera sees each ground-truth tip (our extension:
// groundtruth_cameras.csv beside groundtruth.csv).
struct GroundTruthViewRow {
  int frame = 0;
  std::string camera;
  int id = 0;
  double u = 0, v = 0;  // pixels
  bool hidden = false;  // occluded by another object or outside the image
};

struct TrackRow {
  int frame = 0;
  double time_s = 0;
  int id = 0;
  double x_mm = 0, y_mm = 0, z_mm = 0, yaw_deg = 0, pitch_deg = 0;
  std::string state;  // "touch" or "hover"
};

struct DetectionRow {
  int frame = 0;
  std::string camera;
  double u = 0, v = 0, yaw_deg = 0, score = 0;
};

struct FingertipRow {
  int frame = 0;
  std::string finger;  // thumb, index, middle, ring, little
  double u = 0, v = 0, x_mm = 0, y_mm = 0, z_mm = 0;  // depth camera frame
};

struct DepthGroundTruthRow {
  int frame = 0;
  std::string finger;
  double u = 0, v = 0, depth_mm = 0;
};

// One raw record while parsing: lets a schema name its file and line.
class CsvRecord {
 public:
  CsvRecord(const std::string& file, int line, std::vector<std::string> fields, const std::vector<std::string>* header)
      : file_(file), line_(line), fields_(std::move(fields)), header_(header) {}
  int Int(size_t col) const;
  double Double(size_t col) const;  // finite
  const std::string& Str(size_t col) const;
  bool Bool01(size_t col) const;    // "0"/"1" (also "true"/"false")
  [[noreturn]] void Fail(size_t col, const std::string& what) const;

 private:
  const std::string& file_;
  int line_;
  std::vector<std::string> fields_;
  const std::vector<std::string>* header_;
};

template <class Row>
struct CsvSchema;  // specialised in csv.cc for each row type above

template <class Row>
std::vector<Row> ReadCsvRows(const std::string& path);
template <class Row>
std::vector<Row> ParseCsvRows(const std::string& text, const std::string& file_name);
template <class Row>
std::string RowsToCsv(const std::vector<Row>& rows);
template <class Row>
void WriteCsvRows(const std::string& path, const std::vector<Row>& rows);

}  // namespace mt
