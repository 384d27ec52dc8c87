#include "engine/io/csv.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "engine/core/error.h"
#include "engine/io/atomic_file.h"

namespace mt {

void CsvRecord::Fail(size_t col, const std::string& what) const {
  const std::string name = (header_ && col < header_->size()) ? (*header_)[col] : "column " + std::to_string(col + 1);
  throw InputError(file_, "line " + std::to_string(line_) + ": " + name, what);
}

const std::string& CsvRecord::Str(size_t col) const {
  if (col >= fields_.size()) Fail(col, "missing");
  return fields_[col];
}

int CsvRecord::Int(size_t col) const {
  const std::string& s = Str(col);
  int v = 0;
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || p != s.data() + s.size()) Fail(col, "expected an integer, got '" + s + "'");
  return v;
}

double CsvRecord::Double(size_t col) const {
  const std::string& s = Str(col);
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size()) Fail(col, "expected a number, got '" + s + "'");
  if (!std::isfinite(v)) Fail(col, "expected a finite number, got '" + s + "'");
  return v;
}

bool CsvRecord::Bool01(size_t col) const {
  const std::string& s = Str(col);
  if (s == "1" || s == "true") return true;
  if (s == "0" || s == "false") return false;
  Fail(col, "expected 0 or 1, got '" + s + "'");
}

namespace {

std::vector<std::string> SplitLine(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : line) {
    if (c == ',') {
      out.push_back(cur);
      cur.clear();
    } else if (c != '\r') {
      cur.push_back(c);
    }
  }
  out.push_back(cur);
  return out;
}

// %.6g loses sub-micrometre detail of coordinates; %.9g keeps them and stays short.
void Num(std::string& out, double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  out += buf;
}

template <class... T>
void Fields(std::string& out, const T&... v) {
  bool first = true;
  auto one = [&](const auto& x) {
    if (!first) out += ',';
    first = false;
    using X = std::decay_t<decltype(x)>;
    if constexpr (std::is_same_v<X, std::string>) out += x;
    else if constexpr (std::is_same_v<X, bool>) out += x ? '1' : '0';
    else if constexpr (std::is_integral_v<X>) out += std::to_string(x);
    else Num(out, x);
  };
  (one(v), ...);
  out += '\n';
}

}  // namespace

template <>
struct CsvSchema<GroundTruthTipRow> {
  static constexpr const char* kHeader = "frame,id,x_mm,y_mm,z_mm,yaw_deg,pitch_deg,touching";
  static GroundTruthTipRow Parse(const CsvRecord& r) {
    return {r.Int(0), r.Int(1), r.Double(2), r.Double(3), r.Double(4), r.Double(5), r.Double(6), r.Bool01(7)};
  }
  static void Format(const GroundTruthTipRow& g, std::string& out) {
    Fields(out, g.frame, g.id, g.x_mm, g.y_mm, g.z_mm, g.yaw_deg, g.pitch_deg, g.touching);
  }
};

template <>
struct CsvSchema<GroundTruthViewRow> {
  static constexpr const char* kHeader = "frame,camera,id,u,v,hidden";
  static GroundTruthViewRow Parse(const CsvRecord& r) {
    return {r.Int(0), r.Str(1), r.Int(2), r.Double(3), r.Double(4), r.Bool01(5)};
  }
  static void Format(const GroundTruthViewRow& g, std::string& out) {
    Fields(out, g.frame, g.camera, g.id, g.u, g.v, g.hidden);
  }
};

template <>
struct CsvSchema<TrackRow> {
  static constexpr const char* kHeader = "frame,time_s,id,x_mm,y_mm,z_mm,yaw_deg,pitch_deg,state";
  static TrackRow Parse(const CsvRecord& r) {
    TrackRow t{r.Int(0), r.Double(1), r.Int(2), r.Double(3), r.Double(4), r.Double(5), r.Double(6), r.Double(7), r.Str(8)};
    if (t.state != "touch" && t.state != "hover") r.Fail(8, "expected touch or hover, got '" + t.state + "'");
    return t;
  }
  static void Format(const TrackRow& t, std::string& out) {
    Fields(out, t.frame, t.time_s, t.id, t.x_mm, t.y_mm, t.z_mm, t.yaw_deg, t.pitch_deg, t.state);
  }
};

template <>
struct CsvSchema<DetectionRow> {
  static constexpr const char* kHeader = "frame,camera,u,v,yaw_deg,score";
  static DetectionRow Parse(const CsvRecord& r) {
    DetectionRow d{r.Int(0), r.Str(1), r.Double(2), r.Double(3), r.Double(4), r.Double(5)};
    if (d.score < 0 || d.score > 1) r.Fail(5, "expected a score in 0..1");
    return d;
  }
  static void Format(const DetectionRow& d, std::string& out) {
    Fields(out, d.frame, d.camera, d.u, d.v, d.yaw_deg, d.score);
  }
};

namespace {
bool IsFingerName(const std::string& s) {
  return s == "thumb" || s == "index" || s == "middle" || s == "ring" || s == "little";
}
}  // namespace

template <>
struct CsvSchema<FingertipRow> {
  static constexpr const char* kHeader = "frame,finger,u,v,x_mm,y_mm,z_mm";
  static FingertipRow Parse(const CsvRecord& r) {
    FingertipRow f{r.Int(0), r.Str(1), r.Double(2), r.Double(3), r.Double(4), r.Double(5), r.Double(6)};
    if (!IsFingerName(f.finger)) r.Fail(1, "expected thumb, index, middle, ring or little, got '" + f.finger + "'");
    return f;
  }
  static void Format(const FingertipRow& f, std::string& out) {
    Fields(out, f.frame, f.finger, f.u, f.v, f.x_mm, f.y_mm, f.z_mm);
  }
};

template <>
struct CsvSchema<DepthGroundTruthRow> {
  static constexpr const char* kHeader = "frame,finger,u,v,depth_mm";
  static DepthGroundTruthRow Parse(const CsvRecord& r) {
    DepthGroundTruthRow f{r.Int(0), r.Str(1), r.Double(2), r.Double(3), r.Double(4)};
    if (!IsFingerName(f.finger)) r.Fail(1, "expected thumb, index, middle, ring or little, got '" + f.finger + "'");
    return f;
  }
  static void Format(const DepthGroundTruthRow& f, std::string& out) {
    Fields(out, f.frame, f.finger, f.u, f.v, f.depth_mm);
  }
};

template <class Row>
std::vector<Row> ParseCsvRows(const std::string& text, const std::string& file_name) {
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line)) throw InputError(file_name, "line 1", "empty file, expected the header");
  if (!line.empty() && line.back() == '\r') line.pop_back();
  const std::vector<std::string> header = SplitLine(CsvSchema<Row>::kHeader);
  if (line != CsvSchema<Row>::kHeader)
    throw InputError(file_name, "line 1", std::string("expected header '") + CsvSchema<Row>::kHeader + "'");
  std::vector<Row> rows;
  int n = 1;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty() || line == "\r") continue;
    std::vector<std::string> fields = SplitLine(line);
    if (fields.size() != header.size())
      throw InputError(file_name, "line " + std::to_string(n),
                       "expected " + std::to_string(header.size()) + " fields, got " + std::to_string(fields.size()));
    rows.push_back(CsvSchema<Row>::Parse(CsvRecord(file_name, n, std::move(fields), &header)));
  }
  return rows;
}

template <class Row>
std::vector<Row> ReadCsvRows(const std::string& path) {
  return ParseCsvRows<Row>(ReadTextFile(path), path);
}

template <class Row>
std::string RowsToCsv(const std::vector<Row>& rows) {
  std::string out = std::string(CsvSchema<Row>::kHeader) + "\n";
  for (const auto& r : rows) CsvSchema<Row>::Format(r, out);
  return out;
}

template <class Row>
void WriteCsvRows(const std::string& path, const std::vector<Row>& rows) {
  WriteFileAtomic(path, RowsToCsv(rows));
}

#define MT_INSTANTIATE_CSV(Row)                                                      \
  template std::vector<Row> ReadCsvRows<Row>(const std::string&);                    \
  template std::vector<Row> ParseCsvRows<Row>(const std::string&, const std::string&); \
  template std::string RowsToCsv<Row>(const std::vector<Row>&);                      \
  template void WriteCsvRows<Row>(const std::string&, const std::vector<Row>&);
MT_INSTANTIATE_CSV(GroundTruthTipRow)
MT_INSTANTIATE_CSV(GroundTruthViewRow)
MT_INSTANTIATE_CSV(TrackRow)
MT_INSTANTIATE_CSV(DetectionRow)
MT_INSTANTIATE_CSV(FingertipRow)
MT_INSTANTIATE_CSV(DepthGroundTruthRow)
#undef MT_INSTANTIATE_CSV

}  // namespace mt
