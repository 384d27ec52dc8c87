#include "engine/io/json_cursor.h"

#include <cmath>

#include "engine/core/error.h"
#include "engine/io/atomic_file.h"

namespace mt {

nlohmann::json JsonCursor::ParseFile(const std::string& file) { return ParseText(ReadTextFile(file), file); }

nlohmann::json JsonCursor::ParseText(const std::string& text, const std::string& file) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // byte offset -> line number, for a message a person can act on
    size_t line = 1;
    for (size_t i = 0; i < e.byte && i < text.size(); ++i) line += text[i] == '\n';
    throw InputError(file, "line " + std::to_string(line), "invalid JSON");
  } catch (const nlohmann::json::out_of_range&) {
    // e.g. 1e999: JSON has no infinities, so an overflowing literal is the
    // only way a non-finite number reaches us
    throw InputError(file, "", "number out of range (non-finite values are not allowed)");
  }
}

void JsonCursor::Fail(const std::string& what) const { throw InputError(file_, path_, what); }

bool JsonCursor::Has(std::string_view key) const { return j_->is_object() && j_->contains(key); }

JsonCursor JsonCursor::Get(std::string_view key) const {
  if (!j_->is_object()) Fail("expected an object");
  auto it = j_->find(key);
  const std::string sub = path_.empty() ? std::string(key) : path_ + "." + std::string(key);
  if (it == j_->end()) throw InputError(file_, sub, "missing");
  return JsonCursor(*it, file_, sub);
}

size_t JsonCursor::Size() const {
  if (!j_->is_array()) Fail("expected an array");
  return j_->size();
}

JsonCursor JsonCursor::At(size_t i) const {
  if (!j_->is_array()) Fail("expected an array");
  return JsonCursor(j_->at(i), file_, path_ + "[" + std::to_string(i) + "]");
}

double JsonCursor::Number() const {
  if (!j_->is_number()) Fail("expected a number");
  double v = j_->get<double>();
  if (!std::isfinite(v)) Fail("expected a finite number");
  return v;
}

int JsonCursor::Int() const {
  if (!j_->is_number_integer()) Fail("expected an integer");
  return j_->get<int>();
}

std::string JsonCursor::String() const {
  if (!j_->is_string()) Fail("expected a string");
  return j_->get<std::string>();
}

cv::Point2d JsonCursor::Point2() const {
  if (!j_->is_array() || j_->size() != 2 || !(*j_)[0].is_number() || !(*j_)[1].is_number())
    Fail("expected [u, v]");
  cv::Point2d p((*j_)[0].get<double>(), (*j_)[1].get<double>());
  if (!std::isfinite(p.x) || !std::isfinite(p.y)) Fail("expected finite numbers");
  return p;
}

cv::Point3d JsonCursor::Point3() const {
  if (!j_->is_array() || j_->size() != 3) Fail("expected [x, y, z]");
  for (int k = 0; k < 3; ++k)
    if (!(*j_)[k].is_number()) Fail("expected [x, y, z]");
  cv::Point3d p((*j_)[0].get<double>(), (*j_)[1].get<double>(), (*j_)[2].get<double>());
  if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) Fail("expected finite numbers");
  return p;
}

std::optional<cv::Point2d> JsonCursor::Point2OrNull(const char* what) const {
  if (j_->is_null()) return std::nullopt;
  if (!j_->is_array() || j_->size() != 2 || !(*j_)[0].is_number() || !(*j_)[1].is_number()) Fail(what);
  cv::Point2d p((*j_)[0].get<double>(), (*j_)[1].get<double>());
  if (!std::isfinite(p.x) || !std::isfinite(p.y)) Fail("expected finite numbers");
  return p;
}

}  // namespace mt
