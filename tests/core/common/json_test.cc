// Tests of core/common/json.h against hand-written JSON text and by parsing the output with
// yaml-cpp.
#include "core/common/json.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <limits>
#include <stdexcept>

namespace aerosens {
namespace {

TEST(JsonWriterTest, PrettyPrintedText) {
  JsonWriter w(2);
  w.BeginObject();
  w.Field("name", "steady");
  w.Field("seed", std::uint64_t{18446744073709551615ull});
  w.Field("rmse", 0.1);
  w.Field("bad", std::numeric_limits<double>::quiet_NaN());
  w.Field("ok", true);
  w.Key("values").Value(std::vector<double>{1.0, -0.5, 2e-7});
  w.Key("runs").BeginArray();
  w.BeginObject().Field("i", 1).EndObject();
  w.BeginObject().EndObject();
  w.EndArray();
  w.Key("none").Null();
  w.EndObject();
  EXPECT_EQ(w.TakeString(),
            "{\n"
            "  \"name\": \"steady\",\n"
            "  \"seed\": 18446744073709551615,\n"
            "  \"rmse\": 0.1,\n"
            "  \"bad\": null,\n"
            "  \"ok\": true,\n"
            "  \"values\": [1, -0.5, 2e-07],\n"
            "  \"runs\": [\n"
            "    {\n"
            "      \"i\": 1\n"
            "    },\n"
            "    {}\n"
            "  ],\n"
            "  \"none\": null\n"
            "}\n");
}

TEST(JsonWriterTest, CompactText) {
  JsonWriter w(0);
  w.BeginArray()
      .Value(1)
      .Value("a")
      .BeginObject()
      .Field("k", -0.0)
      .EndObject()
      .BeginArray()
      .EndArray()
      .EndArray();
  EXPECT_EQ(w.TakeString(), "[1,\"a\",{\"k\":-0},[]]");
}

TEST(JsonWriterTest, EscapesStrings) {
  EXPECT_EQ(JsonQuote("a\"b\\c\n\t\x01"), "\"a\\\"b\\\\c\\n\\t\\u0001\"");
  EXPECT_EQ(JsonQuote("grad: \xc2\xb0"), "\"grad: \xc2\xb0\"");  // UTF-8 passes through
}

TEST(JsonWriterTest, ReadsBackWithYamlCpp) {
  JsonWriter w;
  w.BeginObject();
  w.Field("text", "line1\nline2 \"quoted\" \\ end");
  w.Field("x", 0.30000000000000004);
  w.Field("inf", std::numeric_limits<double>::infinity());
  w.Field("n", std::int64_t{-42});
  w.Key("list").BeginArray().Value(1.5).Value(2.5).EndArray();
  w.EndObject();
  const YAML::Node root = YAML::Load(w.TakeString());
  EXPECT_EQ(root["text"].as<std::string>(), "line1\nline2 \"quoted\" \\ end");
  EXPECT_EQ(root["x"].as<double>(), 0.30000000000000004);
  EXPECT_TRUE(root["inf"].IsNull());
  EXPECT_EQ(root["n"].as<int>(), -42);
  ASSERT_EQ(root["list"].size(), 2u);
  EXPECT_EQ(root["list"][1].as<double>(), 2.5);
}

TEST(JsonWriterTest, MisuseThrowsLogicError) {
  {
    JsonWriter w;
    w.BeginObject();
    EXPECT_THROW(w.Value(1), std::logic_error);  // no key
  }
  {
    JsonWriter w;
    w.BeginArray();
    EXPECT_THROW(w.EndObject(), std::logic_error);
    EXPECT_THROW(w.Key("k"), std::logic_error);
    EXPECT_THROW(w.TakeString(), std::logic_error);  // unclosed
  }
  {
    JsonWriter w;
    w.Value(1);
    EXPECT_THROW(w.Value(2), std::logic_error);  // second top-level value
  }
}

}  // namespace
}  // namespace aerosens
