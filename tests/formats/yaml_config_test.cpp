#include "formats/yaml_config.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace stepaside::formats {
namespace {

using ::testing::HasSubstr;

struct Inner {
  double rate = 10.0;
  bool enabled = true;
  template <class V>
  void visit(V& v) {
    v("rate", rate, "Hz");
    v("enabled", enabled, "on or off");
  }
};

struct Outer {
  int count = 3;
  std::string name = "x";
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  Inner inner;
  template <class V>
  void visit(V& v) {
    v("count", count, "how many");
    v("name", name, "a name");
    v("offset", offset, "m");
    v("inner", inner, "nested settings");
  }
};

std::string error_of(const std::string& yaml) {
  try {
    Outer o;
    read_config(YamlNode::load_string(yaml, "test.yaml"), o);
  } catch (const FormatError& e) {
    return e.what();
  }
  return "";
}

TEST(ReadConfig, OverridesOnlyWhatIsGiven) {
  Outer o;
  read_config(YamlNode::load_string("count: 7\ninner: {rate: 20.5}\noffset: [1, 2, 3]\n", "t.yaml"), o);
  EXPECT_EQ(o.count, 7);
  EXPECT_EQ(o.name, "x");
  EXPECT_DOUBLE_EQ(o.inner.rate, 20.5);
  EXPECT_TRUE(o.inner.enabled);
  EXPECT_EQ(o.offset, Eigen::Vector3d(1, 2, 3));
}

TEST(ReadConfig, TypoIsAnErrorWithLineKeyAndSuggestion) {
  const std::string e = error_of("count: 1\ninner:\n  rat: 3\n");
  EXPECT_THAT(e, HasSubstr("test.yaml:3:3"));
  EXPECT_THAT(e, HasSubstr("inner.rat"));
  EXPECT_THAT(e, HasSubstr("did you mean 'rate'"));
}

TEST(ReadConfig, UnknownKeyListsTheAllowedOnes) {
  EXPECT_THAT(error_of("zzzzzzzz: 1\n"), HasSubstr("expected one of: count, name, offset, inner"));
}

TEST(ReadConfig, WrongTypesAreErrors) {
  EXPECT_THAT(error_of("count: many\n"), HasSubstr("test.yaml:1:8: count: expected an integer, got 'many'"));
  EXPECT_THAT(error_of("inner: {enabled: maybe}\n"), HasSubstr("inner.enabled: expected true or false"));
  EXPECT_THAT(error_of("offset: [1, 2]\n"), HasSubstr("offset: expected a list of 3 numbers"));
  EXPECT_THAT(error_of("offset: 4\n"), HasSubstr("offset: expected a list of 3 numbers"));
  EXPECT_THAT(error_of("inner: 5\n"), HasSubstr("inner: expected a map of settings"));
}

TEST(ReadConfig, NanAndInfinityAreErrors) {
  EXPECT_THAT(error_of("inner: {rate: .nan}\n"), HasSubstr("inner.rate: expected a finite number"));
  EXPECT_THAT(error_of("inner: {rate: -.inf}\n"), HasSubstr("expected a finite number"));
}

TEST(ReadConfig, DuplicateKeyIsAnError) {
  EXPECT_THAT(error_of("count: 1\ncount: 2\n"), HasSubstr("count: key given more than once"));
}

TEST(YamlNode, SyntaxErrorNamesTheLine) {
  try {
    YamlNode::load_string("a: [1, 2\nb: 3\n", "broken.yaml");
    FAIL() << "no error";
  } catch (const FormatError& e) {
    EXPECT_THAT(e.what(), HasSubstr("broken.yaml:"));
  }
}

TEST(YamlNode, MissingRequiredKey) {
  const YamlNode n = YamlNode::load_string("a: 1\n", "m.yaml");
  try {
    n["b"];
    FAIL() << "no error";
  } catch (const FormatError& e) {
    EXPECT_THAT(e.what(), HasSubstr("missing required key 'b'"));
  }
}

TEST(YamlNode, MissingFile) {
  EXPECT_THROW(YamlNode::load_file("/nonexistent/x.yaml"), FormatError);
}

}  // namespace
}  // namespace stepaside::formats
