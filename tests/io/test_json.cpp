#include "lbdem/io/json.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "test_helpers.hpp"

namespace {

using lbdem::InputError;
using lbdem::io::Json;

std::string parse_error(const std::string& text) {
  try {
    (void)Json::parse(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return {};
}

TEST(Json, BuildsAndDumpsInInsertionOrder) {
  Json j = Json::object();
  j["re"] = 100.0;
  j["name"] = "cavity";
  j["n"] = 64;
  j["ok"] = true;
  j["none"] = nullptr;
  j["nested"]["tau"] = 0.6;  // null becomes an object
  j["sizes"] = Json::array({32, 64});
  j["sizes"].push_back(128);
  EXPECT_EQ(j.dump(-1),
            R"({"re":100.0,"name":"cavity","n":64,"ok":true,"none":null,"nested":{"tau":0.6},)"
            R"("sizes":[32,64,128]})");
  EXPECT_EQ(Json::object().dump(), "{}");
  Json small = Json::object();
  small["a"] = Json::array({1, "x"});
  EXPECT_EQ(small.dump(2), "{\n  \"a\": [\n    1,\n    \"x\"\n  ]\n}");
}

TEST(Json, ArraysFromVectors) {
  const Json a = std::vector<double>{0.5, 1.5};
  const Json b = std::vector<std::string>{"x", "y"};
  EXPECT_EQ(a.dump(-1), "[0.5,1.5]");
  EXPECT_EQ(b.dump(-1), R"(["x","y"])");
  const Json c = std::filesystem::path("out") / "run";
  EXPECT_EQ(c.as_string(), "out/run");
}

TEST(Json, EscapesStrings) {
  const Json s(std::string("q\"b\\n\n\t\x01 \xc3\xa9"));
  EXPECT_EQ(s.dump(), R"("q\"b\\n\n\t\u0001 )"
                      "\xc3\xa9\"");
  EXPECT_EQ(Json::parse(s.dump()), s);
}

TEST(Json, NonFiniteNumbersAreWrittenAsNull) {
  Json j = Json::object();
  j["a"] = std::numeric_limits<double>::quiet_NaN();
  j["b"] = -std::numeric_limits<double>::infinity();
  EXPECT_EQ(j.dump(-1), R"({"a":null,"b":null})");
  EXPECT_TRUE(Json::parse(j.dump())["a"].is_null());
}

TEST(Json, RoundTripIsExact) {
  Json j = Json::object();
  j["third"] = 1.0 / 3.0;
  j["tiny"] = 4.9e-324;
  j["big"] = 1.7976931348623157e308;
  j["i64"] = std::int64_t{9007199254740993};  // 2^53 + 1: not a double
  j["neg"] = -0.5;
  j["unicode"] = "\xe2\x88\x87\xc2\xb7\xcf\x83";
  j["list"] = Json::array({Json::array(), Json::object(), false, nullptr});
  const Json back = Json::parse(j.dump(2));
  EXPECT_EQ(back, j);
  EXPECT_EQ(back["third"].as_double(), 1.0 / 3.0);
  EXPECT_EQ(back["i64"].as_int(), 9007199254740993);
  EXPECT_TRUE(back["i64"].is_integer());
  EXPECT_FALSE(back["neg"].is_integer());
}

TEST(Json, ParsesStandardText) {
  const Json j = Json::parse(
      " {\"a\": [1, -2.5e3, true, null], \"s\": \"x\\u00e9\\ud83d\\ude00\\/\", \"o\": {}} ");
  EXPECT_EQ(j["a"].size(), 4U);
  EXPECT_EQ(j["a"][1].as_double(), -2500.0);
  EXPECT_EQ(j["s"].as_string(), "x\xc3\xa9\xf0\x9f\x98\x80/");
  EXPECT_TRUE(j["o"].is_object());
  EXPECT_EQ(j.keys().size(), 3U);
}

TEST(Json, ParseErrorsNameTheLineAndColumn) {
  EXPECT_EQ(parse_error("{\n  \"a\": 1,\n  \"b\" 2\n}"),
            "lbdem: JSON parse error at line 3, column 7: expected ':' after the key");
  EXPECT_EQ(parse_error("[1, 2"),
            "lbdem: JSON parse error at line 1, column 6: expected ',' or "
            "']' in an array");
  EXPECT_EQ(parse_error("01"),
            "lbdem: JSON parse error at line 1, column 3: leading zeros are "
            "not allowed");
  EXPECT_EQ(parse_error("{\"a\":1,\"a\":2}"),
            "lbdem: JSON parse error at line 1, column 8: duplicate key 'a'");
  EXPECT_EQ(parse_error("[NaN]"),
            "lbdem: JSON parse error at line 1, column 2: unexpected "
            "character 'N'");
  EXPECT_EQ(parse_error("{} x"),
            "lbdem: JSON parse error at line 1, column 4: unexpected text after the JSON value");
  EXPECT_EQ(parse_error("\"abc"),
            "lbdem: JSON parse error at line 1, column 5: unterminated "
            "string");
}

TEST(Json, TypeErrorsAreClear) {
  const Json j = Json::parse(R"({"a": "text"})");
  try {
    (void)j["a"].as_double();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "lbdem: JSON value is a string, expected a number");
  }
  try {
    (void)j["missing"];
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "lbdem: JSON object has no member 'missing'");
  }
  EXPECT_FALSE(j.contains("missing"));
  Json arr = Json::array({1});
  EXPECT_THROW((void)arr[std::size_t{3}], InputError);
  EXPECT_THROW(arr["k"] = 1, InputError);
}

TEST(Json, WriteAndReadFile) {
  const auto path = lbdem_io_test::scratch_dir() / "run" / "summary.json";
  Json j = Json::object();
  j["inputs"]["re"] = 400.0;
  j["results"]["mlups"] = 12.5;
  lbdem::io::write_json(path, j);
  const std::string text = lbdem_io_test::slurp(path);
  EXPECT_EQ(text.back(), '\n');
  EXPECT_EQ(lbdem::io::read_json(path), j);
  EXPECT_THROW((void)lbdem::io::read_json(path.parent_path() / "nope.json"), InputError);
}

}  // namespace
