#include "engine/mirror/detector_options.h"

#include <set>

#include <gtest/gtest.h>


namespace mt::mirror {
namespace {

TEST(DetectorOptions, TableCoversEveryFieldOnceWithDefaultsInRange) {
  DetectorOptions defaults;
  EXPECT_NO_THROW(defaults.Check());
  std::set<std::string> names;
  for (const auto& info : DetectorOptionTable()) {
    EXPECT_TRUE(names.insert(info.name).second) << info.name;
    EXPECT_GE(defaults.*info.field, info.min) << info.name;
    EXPECT_LE(defaults.*info.field, info.max) << info.name;
  }
  // Every double in the struct is in the table (the struct holds only them).
  EXPECT_EQ(names.size() * sizeof(double), sizeof(DetectorOptions));
}

TEST(DetectorOptions, CheckNamesTheFieldOutOfRange) {
  DetectorOptions o;
  o.pair_angle_deg = 90;
  try {
    o.Check();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("pair_angle_deg"), std::string::npos);
  }
}

}  // namespace
}  // namespace mt::mirror
