#include "engine/io/clicks_file.h"

#include "engine/io/atomic_file.h"
#include "engine/io/json_cursor.h"

namespace mt {

int CameraClicks::CountPoints() const {
  int n = 0;
  for (const auto& p : points) n += p.has_value();
  return n;
}

namespace {

std::vector<MaybePoint> ReadPointList(const JsonCursor& list) {
  std::vector<MaybePoint> out;
  for (size_t i = 0; i < list.Size(); ++i) out.push_back(list.At(i).Point2OrNull());
  return out;
}

nlohmann::json PointListJson(const std::vector<MaybePoint>& pts) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& p : pts) a.push_back(p ? nlohmann::json{p->x, p->y} : nlohmann::json(nullptr));
  return a;
}

}  // namespace

Clicks ParseClicksJson(const std::string& text, const std::string& file_name, int num_box_points) {
  const nlohmann::json j = JsonCursor::ParseText(text, file_name);
  JsonCursor root(j, file_name);
  Clicks clicks;
  clicks.box = root.Has("box") ? root.Get("box").String() : "";
  JsonCursor cams = root.Get("cameras");
  if (!cams.json().is_object()) cams.Fail("expected an object of cameras");
  if (cams.json().empty()) cams.Fail("no cameras");
  for (auto it = cams.json().begin(); it != cams.json().end(); ++it) {
    JsonCursor cam = cams.Get(it.key());
    CameraClicks cc;
    JsonCursor size = cam.Get("image_size");
    if (size.Size() != 2) size.Fail("expected [width, height]");
    cc.image_size = {size.At(0).Int(), size.At(1).Int()};
    if (cc.image_size.width <= 0 || cc.image_size.height <= 0) size.Fail("must be positive");
    cc.points = ReadPointList(cam.Get("points"));
    if (num_box_points > 0 && static_cast<int>(cc.points.size()) != num_box_points)
      cam.Get("points").Fail("expected " + std::to_string(num_box_points) + " entries, one per box point, got " +
                             std::to_string(cc.points.size()));
    if (cam.Has("reflections")) {
      cc.reflections = ReadPointList(cam.Get("reflections"));
      if (cc.reflections.size() != cc.points.size())
        cam.Get("reflections").Fail("expected one entry per box point");
    }
    if (cam.Has("display_corners")) {
      cc.display_corners = ReadPointList(cam.Get("display_corners"));
      if (cc.display_corners.size() != 4) cam.Get("display_corners").Fail("expected 4 entries: BL, BR, TR, TL");
    }
    if (cam.Has("sensor")) {
      JsonCursor s = cam.Get("sensor");
      SensorConstants sc;
      sc.dx_mm = s.Get("dx_mm").Number();
      sc.dy_mm = s.Get("dy_mm").Number();
      sc.ncx = s.Get("ncx").Number();
      sc.nfx = s.Get("nfx").Number();
      sc.cx_px = s.Get("cx_px").Number();
      sc.cy_px = s.Get("cy_px").Number();
      if (sc.dx_mm <= 0) s.Get("dx_mm").Fail("must be positive");
      if (sc.dy_mm <= 0) s.Get("dy_mm").Fail("must be positive");
      if (sc.ncx <= 0) s.Get("ncx").Fail("must be positive");
      if (sc.nfx <= 0) s.Get("nfx").Fail("must be positive");
      cc.sensor = sc;
    }
    clicks.cameras[it.key()] = std::move(cc);
  }
  return clicks;
}

Clicks ReadClicksFile(const std::string& path, int num_box_points) {
  return ParseClicksJson(ReadTextFile(path), path, num_box_points);
}

std::string ClicksToJson(const Clicks& clicks) {
  nlohmann::json j;
  j["box"] = clicks.box;
  j["cameras"] = nlohmann::json::object();
  for (const auto& [name, cc] : clicks.cameras) {
    nlohmann::json c;
    c["image_size"] = {cc.image_size.width, cc.image_size.height};
    c["points"] = PointListJson(cc.points);
    if (!cc.reflections.empty()) c["reflections"] = PointListJson(cc.reflections);
    if (!cc.display_corners.empty()) c["display_corners"] = PointListJson(cc.display_corners);
    if (cc.sensor) {
      const auto& s = *cc.sensor;
      c["sensor"] = {{"dx_mm", s.dx_mm}, {"dy_mm", s.dy_mm}, {"ncx", s.ncx},
                     {"nfx", s.nfx},     {"cx_px", s.cx_px}, {"cy_px", s.cy_px}};
    }
    j["cameras"][name] = c;
  }
  return j.dump(2) + "\n";
}

void WriteClicksFile(const std::string& path, const Clicks& clicks) { WriteFileAtomic(path, ClicksToJson(clicks)); }

}  // namespace mt
