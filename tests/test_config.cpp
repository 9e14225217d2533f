// YAML and XML config loading, and errors that name file, key and problem.
#include <gtest/gtest.h>

#include <fstream>

#include "vsgrasp/files/config.hpp"

using namespace vsgrasp;

namespace {
std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Config, YamlValuesAndNesting) {
  const auto c = parse_yaml(
      "servo:\n"
      "  rate: 20\n"
      "  arm_gain: [0.6, 0.1, 3]\n"
      "  single_dof: yes\n"
      "  name: pbvs\n",
      "servo.yaml");
  const ConfigNode& s = c->child("servo");
  EXPECT_EQ(s.get_int("rate"), 20);
  EXPECT_EQ(s.get_doubles("arm_gain", 3)[1], 0.1);
  EXPECT_TRUE(s.get_bool("single_dof"));
  EXPECT_EQ(s.get_string("name"), "pbvs");
  EXPECT_EQ(s.get_double("missing", 1.5), 1.5);
  EXPECT_EQ(s.child("arm_gain").line(), 3);
  EXPECT_EQ(s.child("arm_gain").path(), "servo.arm_gain");
}

TEST(Config, YamlErrorsNameFileLineKeyAndProblem) {
  const auto c = parse_yaml("a:\n  b: fast\n  v: [1, 2]\n", "cfg.yaml");
  EXPECT_EQ(error_of([&] { c->child("a").get_double("b"); }),
            "cfg.yaml:2: key 'a.b': expected a number, got 'fast'");
  EXPECT_EQ(error_of([&] { c->child("a").get_doubles("v", 3); }),
            "cfg.yaml:3: key 'a.v': expected 3 numbers, got 2");
  EXPECT_EQ(error_of([&] { c->child("a").child("z"); }), "cfg.yaml:2: key 'a': missing key 'z'");
  const std::string syntax = error_of([] { parse_yaml("a: [1, 2\nb: 3\n", "broken.yaml"); });
  EXPECT_NE(syntax.find("broken.yaml:"), std::string::npos) << syntax;
  EXPECT_NE(syntax.find("YAML syntax error"), std::string::npos) << syntax;
  const std::string dup = error_of([] { parse_yaml("a: 1\na: 2\n", "dup.yaml"); });
  EXPECT_NE(dup.find("dup.yaml:2: key 'a': duplicate key"), std::string::npos) << dup;
}

TEST(Config, XmlElementsAttributesAndSequences) {
  const auto c = parse_xml(
      "<?xml version=\"1.0\"?>\n"
      "<conf version=\"2\">\n"
      "  <ecm><mask><size>5</size></mask></ecm>\n"
      "  <point>1 2 3</point>\n"
      "  <point>4, 5, 6</point>\n"
      "</conf>\n",
      "tracker.xml");
  const ConfigNode& conf = c->child("conf");
  EXPECT_EQ(conf.get_int("version"), 2);
  EXPECT_EQ(conf.child("ecm").child("mask").get_int("size"), 5);
  ASSERT_TRUE(conf.child("point").is_sequence());
  EXPECT_EQ(conf.child("point").at(1).as_doubles(3)[2], 6);
  EXPECT_EQ(conf.child("point").at(1).line(), 5);
  EXPECT_EQ(error_of([&] { conf.child("ecm").child("mask").child("size").as_bool(); }),
            "tracker.xml:3: key 'conf.ecm.mask.size': expected true or false, got '5'");
  const std::string syntax = error_of([] { parse_xml("<a>\n<b></a>\n", "bad.xml"); });
  EXPECT_NE(syntax.find("bad.xml:"), std::string::npos) << syntax;
  EXPECT_NE(syntax.find("XML syntax error"), std::string::npos) << syntax;
}

TEST(Config, FilesByExtension) {
  const std::string dir = ::testing::TempDir();
  {
    std::ofstream(dir + "/ok.yml") << "k: 3\n";
  }
  EXPECT_EQ(load_config(dir + "/ok.yml")->get_int("k"), 3);
  EXPECT_EQ(error_of([&] { load_config(dir + "/none.yaml"); }), dir + "/none.yaml: cannot open file");
  {
    std::ofstream(dir + "/x.ini") << "k=3\n";
  }
  EXPECT_NE(error_of([&] { load_config(dir + "/x.ini"); }).find("unknown config format"), std::string::npos);
}
