#include "core/util/json_message.h"

#include <gtest/gtest.h>

#include "hvcast/v1/series.pb.h"

namespace hvc {
namespace {

std::string error_of(const std::string& text) {
  hvcast::v1::SeriesManifest manifest;
  const Status s = parse_json_message(text, manifest, "path.json");
  EXPECT_FALSE(s.ok());
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  return s.message();
}

TEST(ParseJsonMessage, ReadsAValidMessage) {
  hvcast::v1::SeriesManifest manifest;
  ASSERT_TRUE(
      parse_json_message(R"({"program": "psi4", "spacing_bohr": 0.25})", manifest, "m.json").ok());
  EXPECT_EQ(manifest.program(), "psi4");
  EXPECT_DOUBLE_EQ(manifest.spacing_bohr(), 0.25);
}

TEST(ParseJsonMessage, NamesTheLineAndColumnOfASyntaxError) {
  const std::string text = "{\n  \"program\": \"psi4\",\n  \"spacing_bohr\": 0.25x\n}\n";
  const std::string e = error_of(text);
  EXPECT_EQ(e.rfind("path.json: ", 0), 0u) << e;
  EXPECT_NE(e.find("at line 3, column 19"), std::string::npos) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos) << "the snippet and caret are gone: " << e;
}

TEST(ParseJsonMessage, NamesTheFieldThatIsUnknown) {
  const std::string e = error_of(R"({"program": "psi4", "spacing": 0.25})");
  EXPECT_NE(e.find("spacing"), std::string::npos) << e;
  EXPECT_EQ(e.rfind("path.json: ", 0), 0u) << e;
}

TEST(ParseJsonMessage, NamesTheFieldWithAValueOfTheWrongType) {
  const std::string e = error_of(R"({"spacing_bohr": "wide"})");
  EXPECT_NE(e.find("spacing_bohr"), std::string::npos) << e;
}

TEST(LocateJsonError, CountsColumnsFromTheLastLineBreakInTheSnippet) {
  const std::string text = "{\"a\": 1,\n\"b\": ?}";
  // protobuf's shape: the message, up to 20 characters either side, a caret under the place.
  const std::string message = "Unexpected token.\n1,\n\"b\": ?}\n        ^";
  EXPECT_EQ(locate_json_error(text, message), "Unexpected token at line 2, column 6");
}

TEST(LocateJsonError, GivesNoPlaceWhereTheSnippetIsNotUnique) {
  const std::string text = "[1x, 1x]";
  EXPECT_EQ(locate_json_error(text, "Bad number.\n1x\n ^"), "Bad number.");
}

TEST(LocateJsonError, LeavesAMessageWithoutASnippetAsItIs) {
  EXPECT_EQ(locate_json_error("{}", "(frames[0]) x: Cannot find field."),
            "(frames[0]) x: Cannot find field.");
}

}  // namespace
}  // namespace hvc
