#include "engine/io/json_cursor.h"

#include <gtest/gtest.h>

#include "tests/support/temp_dir.h"

namespace mt {
namespace {

TEST(JsonCursor, PathsNameNestedFields) {
  const nlohmann::json j = JsonCursor::ParseText(R"({"a": {"b": [1, 2.5, "x", null]}})", "f.json");
  const JsonCursor root(j, "f.json");
  EXPECT_EQ(root.Get("a").Get("b").At(1).Number(), 2.5);
  EXPECT_EQ(testing::InputErrorOf([&] { root.Get("a").Get("b").At(2).Number(); }), "f.json: a.b[2]: expected a number");
  EXPECT_EQ(testing::InputErrorOf([&] { root.Get("a").Get("c"); }), "f.json: a.c: missing");
  EXPECT_EQ(testing::InputErrorOf([&] { root.Get("a").Get("b").At(1).Int(); }), "f.json: a.b[1]: expected an integer");
  EXPECT_FALSE(root.Get("a").Get("b").At(3).Point2OrNull().has_value());
  EXPECT_EQ(testing::InputErrorOf([&] { root.Get("a").Get("b").Point2(); }), "f.json: a.b: expected [u, v]");
}

TEST(JsonCursor, SyntaxErrorsNameTheLine) {
  EXPECT_EQ(testing::InputErrorOf([] { JsonCursor::ParseText("{\n\"a\": 1,\n\"b\": }\n", "g.json"); }),
            "g.json: line 3: invalid JSON");
}

}  // namespace
}  // namespace mt
