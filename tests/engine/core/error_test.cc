#include "engine/core/error.h"

#include <gtest/gtest.h>

namespace mt {
namespace {

TEST(InputError, NamesFileFieldAndProblem) {
  const InputError e("clicks.json", "cameras.cam1.points[3]", "expected [u, v] or null");
  EXPECT_STREQ(e.what(), "clicks.json: cameras.cam1.points[3]: expected [u, v] or null");
  EXPECT_EQ(e.file(), "clicks.json");
  EXPECT_EQ(e.where(), "cameras.cam1.points[3]");
  EXPECT_STREQ(InputError("a.yaml", "", "cannot open").what(), "a.yaml: cannot open");
}

}  // namespace
}  // namespace mt
