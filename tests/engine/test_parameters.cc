// Case-file parameters: declarations, TOML reading, overrides and error messages.
#include <gtest/gtest.h>

#include "engine/Errors.h"
#include "engine/Parameters.h"

using namespace hfdib;

namespace {

ParameterSet sample() {
  ParameterSet p;
  p.declareReal("fluid.viscosity", 0.01, 0.0, 1e6, "m^2/s", "Kinematic viscosity.");
  p.declareInt3("domain.cells", {8, 8, 8}, 1, 4096, "-", "Cells.");
  p.declareChoice("boundary.x_min.type", "wall", {"wall", "periodic"}, "BC.");
  p.declareBool("output.vdb", true, "VDB.");
  p.declareVec3("fluid.body_force", {0, 0, 0}, -10, 10, "m/s^2", "g.");
  return p;
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Parameters, DefaultsAndReading) {
  ParameterSet p = sample();
  EXPECT_DOUBLE_EQ(p.getReal("fluid.viscosity"), 0.01);
  p.readString("[fluid]\nviscosity = 2\nbody_force = [0, -9.81, 0]\n[domain]\ncells = [4, 5, 6]\n",
               "case.toml");
  EXPECT_DOUBLE_EQ(p.getReal("fluid.viscosity"), 2.0);  // integers are accepted for reals
  EXPECT_DOUBLE_EQ(p.getVec3("fluid.body_force")[1], -9.81);
  EXPECT_EQ(p.getInt3("domain.cells")[2], 6);
  EXPECT_TRUE(p.isSet("fluid.viscosity"));
}

TEST(Parameters, UnknownKeyNamesKeyAndSuggestion) {
  ParameterSet p = sample();
  const std::string msg = errorOf([&] { p.readString("[fluid]\nviscosty = 1\n", "case.toml"); });
  EXPECT_NE(msg.find("case.toml:2"), std::string::npos) << msg;
  EXPECT_NE(msg.find("fluid.viscosty"), std::string::npos) << msg;
  EXPECT_NE(msg.find("did you mean 'fluid.viscosity'"), std::string::npos) << msg;
}

TEST(Parameters, OutOfRangeNamesValueAndRange) {
  ParameterSet p = sample();
  const std::string msg = errorOf([&] { p.readString("fluid.viscosity = -1.0\n", "c.toml"); });
  EXPECT_NE(msg.find("fluid.viscosity"), std::string::npos) << msg;
  EXPECT_NE(msg.find("-1"), std::string::npos) << msg;
  EXPECT_NE(msg.find("[0, 1000000]"), std::string::npos) << msg;
  EXPECT_NE(errorOf([&] { p.readString("domain.cells = [0, 8, 8]\n", "c.toml"); }), "");
}

TEST(Parameters, WrongTypeAndBadChoice) {
  ParameterSet p = sample();
  EXPECT_NE(errorOf([&] { p.readString("fluid.viscosity = \"thick\"\n", "c"); }).find("number"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { p.readString("boundary.x_min.type = \"slip\"\n", "c"); })
                .find("one of \"wall\" \"periodic\""),
            std::string::npos);
  EXPECT_NE(errorOf([&] { p.readString("output.vdb = 1\n", "c"); }).find("boolean"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { p.readString("[fluid\nviscosity = 1\n", "c"); }).find("malformed"),
            std::string::npos);
}

TEST(Parameters, OverridesAndRoundTrip) {
  ParameterSet p = sample();
  p.applyOverride("fluid.viscosity=0.5");
  p.applyOverride("boundary.x_min.type=periodic");  // bare word taken as a string
  p.applyOverride("domain.cells=[16,16,2]");
  EXPECT_DOUBLE_EQ(p.getReal("fluid.viscosity"), 0.5);
  EXPECT_EQ(p.getString("boundary.x_min.type"), "periodic");
  EXPECT_NE(errorOf([&] { p.applyOverride("fluid.nothing=1"); }), "");
  EXPECT_NE(errorOf([&] { p.applyOverride("novalue"); }), "");
  // The resolved TOML reads back to the same values.
  ParameterSet q = sample();
  q.readString(p.toToml(true), "resolved");
  EXPECT_DOUBLE_EQ(q.getReal("fluid.viscosity"), 0.5);
  EXPECT_EQ(q.getInt3("domain.cells")[0], 16);
  EXPECT_EQ(q.getString("boundary.x_min.type"), "periodic");
}
