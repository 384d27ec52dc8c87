#pragma once
// One row per threshold of an options struct: name (as in the settings file
// and the GUI), unit, physical meaning (the GUI's tooltip), the field, and
// its range. The sliders, the settings file and Check() all come from such a
// table, so no field is listed twice.

#include <cmath>
#include <span>
#include <stdexcept>
#include <string>

namespace mt {

template <class Options>
struct OptionInfo {
  const char* name;
  const char* unit;
  const char* meaning;
  double Options::*field;
  double min, max;
};

// Throws std::invalid_argument naming the first field that is not finite or
// outside its range.
template <class Options>
void CheckOptionRanges(const Options& o, std::span<const OptionInfo<Options>> table) {
  for (const auto& info : table) {
    const double v = o.*info.field;
    if (!std::isfinite(v) || v < info.min || v > info.max)
      throw std::invalid_argument(std::string(info.name) + ": " + std::to_string(v) + " is outside [" +
                                  std::to_string(info.min) + ", " + std::to_string(info.max) + "]");
  }
}

}  // namespace mt
