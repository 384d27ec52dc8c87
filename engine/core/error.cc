#include "engine/core/error.h"

namespace mt {
namespace {
std::string Compose(const std::string& file, const std::string& where, const std::string& what) {
  // append, not operator+: GCC 12 warns falsely (-Wrestrict) on the latter
  std::string msg;
  msg.reserve(file.size() + where.size() + what.size() + 4);
  msg.append(file);
  if (!where.empty()) msg.append(": ").append(where);
  msg.append(": ").append(what);
  return msg;
}
}  // namespace

InputError::InputError(std::string file, std::string where, const std::string& what)
    : std::runtime_error(Compose(file, where, what)), file_(std::move(file)), where_(std::move(where)) {}

}  // namespace mt
