#include "lbdem/io/cli.hpp"

#include <gtest/gtest.h>

#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using lbdem::InputError;
using lbdem::io::CommandLine;

// Owns argv storage for a parse call.
struct Args {
  explicit Args(std::vector<std::string> a) : store(std::move(a)) {
    store.insert(store.begin(), "prog");
    for (auto& s : store) ptrs.push_back(s.data());
  }
  int argc() const { return static_cast<int>(ptrs.size()); }
  char** argv() { return ptrs.data(); }
  std::vector<std::string> store;
  std::vector<char*> ptrs;
};

struct Flags {
  double re = 100.0;
  float cfl = 0.5F;
  int n = 64;
  long steps = 1000;
  std::size_t threads = 2;
  unsigned seed = 7;
  bool vtk = false;
  std::string out = "out";
  std::string collision = "bgk";

  CommandLine make() {
    CommandLine cli("cavity", "Lid-driven cavity.");
    cli.option("--re", re, "Reynolds number");
    cli.option("cfl", cfl, "CFL number");  // dashes are optional when registering
    cli.option("--n", n, "cells per side");
    cli.option("--steps", steps, "time steps");
    cli.option("--threads", threads, "OpenMP threads");
    cli.option("--seed", seed, "random seed");
    cli.option("--vtk", vtk, "write VTK output");
    cli.option("--out", out, "output folder");
    cli.choice("--collision", collision, {"bgk", "trt", "mrt"}, "collision operator");
    return cli;
  }
};

// Parses and returns the InputError message (empty if none was thrown).
std::string error_of(std::vector<std::string> a) {
  Flags f;
  CommandLine cli = f.make();
  Args args(std::move(a));
  try {
    cli.parse(args.argc(), args.argv());
  } catch (const InputError& e) {
    return e.what();
  }
  return {};
}

TEST(CommandLine, KeepsDefaultsWithoutArguments) {
  Flags f;
  CommandLine cli = f.make();
  Args args({});
  ASSERT_TRUE(cli.parse(args.argc(), args.argv()));
  EXPECT_EQ(f.re, 100.0);
  EXPECT_EQ(f.collision, "bgk");
  EXPECT_FALSE(cli.given("re"));
}

TEST(CommandLine, ParsesBothValueFormsAndEveryType) {
  Flags f;
  CommandLine cli = f.make();
  Args args({"--re", "400", "--cfl=0.25", "--n", "-3", "--steps=+20", "--threads", "4", "--vtk",
             "--out=run dir", "--collision", "mrt", "--seed=42"});
  ASSERT_TRUE(cli.parse(args.argc(), args.argv()));
  EXPECT_EQ(f.re, 400.0);
  EXPECT_EQ(f.cfl, 0.25F);
  EXPECT_EQ(f.n, -3);
  EXPECT_EQ(f.steps, 20);
  EXPECT_EQ(f.threads, 4U);
  EXPECT_TRUE(f.vtk);
  EXPECT_EQ(f.out, "run dir");
  EXPECT_EQ(f.collision, "mrt");
  EXPECT_EQ(f.seed, 42U);
  EXPECT_TRUE(cli.given("--re"));
}

TEST(CommandLine, ExactDoubleAndScientificNotation) {
  Flags f;
  CommandLine cli = f.make();
  Args args({"--re=1e-3"});
  ASSERT_TRUE(cli.parse(args.argc(), args.argv()));
  EXPECT_EQ(f.re, 1e-3);  // from_chars is correctly rounded: bit-exact
}

TEST(CommandLine, BoolForms) {
  for (const auto& [arg, expect] :
       std::vector<std::pair<std::vector<std::string>, bool>>{{{"--vtk"}, true},
                                                              {{"--vtk=false"}, false},
                                                              {{"--vtk", "no"}, false},
                                                              {{"--vtk=ON"}, true},
                                                              {{"--no-vtk"}, false},
                                                              {{"--vtk", "--n", "8"}, true}}) {
    Flags f;
    f.vtk = !expect;
    CommandLine cli = f.make();
    Args args(arg);
    ASSERT_TRUE(cli.parse(args.argc(), args.argv())) << arg[0];
    EXPECT_EQ(f.vtk, expect) << arg[0];
  }
}

TEST(CommandLine, HelpListsEveryOptionWithItsDefaultAndReturnsFalse) {
  Flags f;
  CommandLine cli = f.make();
  Args args({"--re", "5", "--help"});
  std::ostringstream out;
  EXPECT_FALSE(cli.parse(args.argc(), args.argv(), out));
  const std::string h = out.str();
  EXPECT_NE(h.find("usage: cavity [options]"), std::string::npos) << h;
  EXPECT_NE(h.find("Lid-driven cavity."), std::string::npos);
  EXPECT_NE(h.find("--re <number>"), std::string::npos) << h;
  EXPECT_NE(h.find("Reynolds number (default: 100)"), std::string::npos) << h;
  EXPECT_NE(h.find("CFL number (default: 0.5)"), std::string::npos) << h;
  EXPECT_NE(h.find("--threads <count>"), std::string::npos) << h;
  EXPECT_NE(h.find("write VTK output (default: false)"), std::string::npos) << h;
  EXPECT_NE(h.find("--collision <bgk|trt|mrt>"), std::string::npos) << h;
  EXPECT_NE(h.find("collision operator (default: bgk)"), std::string::npos) << h;
  EXPECT_NE(h.find("-h, --help"), std::string::npos);
  Args shortform({"-h"});
  EXPECT_FALSE(cli.parse(shortform.argc(), shortform.argv(), out));
}

TEST(CommandLine, UnknownOptionSuggestsTheClosest) {
  EXPECT_EQ(error_of({"--collison", "trt"}),
            "lbdem: unknown option '--collison' for cavity; did you mean '--collision'? "
            "(see --help)");
  EXPECT_EQ(error_of({"--frobnicate=1"}),
            "lbdem: unknown option '--frobnicate' for cavity (see --help)");
}

TEST(CommandLine, MissingValue) {
  EXPECT_EQ(error_of({"--re"}), "lbdem: option '--re' needs a value (number)");
  EXPECT_EQ(error_of({"--n", "--re", "3"}), "lbdem: option '--n' needs a value (integer)");
}

TEST(CommandLine, WholeTokenMustParse) {
  EXPECT_EQ(error_of({"--re", "12abc"}),
            "lbdem: option '--re': invalid value '12abc': expected a number");
  EXPECT_EQ(error_of({"--n=2.5"}), "lbdem: option '--n': invalid value '2.5': expected an integer");
  EXPECT_EQ(error_of({"--threads=-1"}),
            "lbdem: option '--threads': invalid value '-1': expected a non-negative integer");
  EXPECT_EQ(error_of({"--n=99999999999"}),
            "lbdem: option '--n': invalid value '99999999999': out of range for this option");
  EXPECT_EQ(error_of({"--re=nan"}),
            "lbdem: option '--re': invalid value 'nan': expected a finite number");
  EXPECT_EQ(error_of({"--re="}), "lbdem: option '--re': invalid value '': expected a number");
  EXPECT_EQ(error_of({"--vtk=maybe"}),
            "lbdem: option '--vtk': invalid value 'maybe': expected true/false, yes/no, on/off or "
            "1/0");
}

TEST(CommandLine, ChoiceMustBeAllowed) {
  EXPECT_EQ(error_of({"--collision", "cumulant"}),
            "lbdem: option '--collision': invalid value 'cumulant': expected one of bgk, trt, mrt");
}

TEST(CommandLine, PositionalArgumentsAreRejected) {
  EXPECT_EQ(error_of({"400"}),
            "lbdem: unexpected argument '400' for cavity (options start with --; see --help)");
}

TEST(CommandLine, RegistrationMistakes) {
  std::string s = "xyz";
  int a = 0;
  CommandLine cli("p", "d");
  EXPECT_THROW(cli.choice("--mode", s, {"a", "b"}, "m"), InputError);
  cli.option("--a", a, "a");
  try {
    cli.option("a", a, "again");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "lbdem: option '--a' is registered twice");
  }
  EXPECT_THROW(cli.option("--help", a, "h"), InputError);
}

TEST(CommandLine, ToJsonRecordsTheValues) {
  Flags f;
  CommandLine cli = f.make();
  Args args({"--re=250", "--collision=trt"});
  ASSERT_TRUE(cli.parse(args.argc(), args.argv()));
  const lbdem::io::Json j = cli.to_json();
  EXPECT_EQ(j["re"].as_double(), 250.0);
  EXPECT_EQ(j["n"].as_int(), 64);
  EXPECT_EQ(j["collision"].as_string(), "trt");
  EXPECT_FALSE(j["vtk"].as_bool());
  EXPECT_EQ(j.keys().front(), "re");  // registration order
}

TEST(RunMain, MapsExceptionsToExitCodes) {
  using lbdem::io::run_main;
  std::ostringstream err;
  EXPECT_EQ(run_main([] { return 0; }, err), 0);
  EXPECT_EQ(run_main([] {}, err), 0);
  EXPECT_EQ(run_main([] { return 7; }, err), 7);
  EXPECT_EQ(run_main([]() -> int { throw InputError("lbdem: bad tau"); }, err), 2);
  EXPECT_EQ(run_main([]() -> int { throw lbdem::StabilityError(5, "cell (1, 2)", "NaN"); }, err),
            3);
  EXPECT_EQ(run_main([]() -> int { throw std::runtime_error("disk full"); }, err), 1);
  EXPECT_EQ(run_main([]() -> int { throw 42; }, err), 1);
  EXPECT_EQ(err.str(),
            "error: bad tau\n"
            "error: run stopped at step 5, cell (1, 2): NaN\n"
            "error: disk full\n"
            "error: unknown exception\n");
}

}  // namespace
