#include "touchtrack/core/params.h"

#include <gtest/gtest.h>

namespace touchtrack {
namespace {

struct ExampleParams {
  static constexpr std::string_view kStage = "test.example";
  float radius_m = 0.02F;
  int n_iterations = 30;
  bool robust = true;
  std::uint64_t seed = 7;

  template <class Visitor>
  void VisitFields(Visitor& v) {
    v("radius_m", radius_m, ParamRange{0.0, 1.0}, "search radius");
    v("n_iterations", n_iterations, ParamRange{1, 1000}, "iterations");
    v("robust", robust, ParamRange{}, "robust weights");
    v("seed", seed, ParamRange{}, "random seed");
  }
};

TEST(ParamsTest, DescribeListsEveryFieldWithDefaultRangeAndDoc) {
  const std::vector<ParamInfo> infos = DescribeParams<ExampleParams>();
  ASSERT_EQ(infos.size(), 4U);
  EXPECT_EQ(infos[0].stage, "test.example");
  EXPECT_EQ(infos[0].name, "radius_m");
  EXPECT_EQ(infos[0].type, "float");
  EXPECT_EQ(infos[0].default_value, "0.02");
  EXPECT_EQ(infos[0].range, "[0, 1]");
  EXPECT_EQ(infos[0].doc, "search radius");
  EXPECT_EQ(infos[1].type, "int");
  EXPECT_EQ(infos[1].range, "[1, 1000]");
  EXPECT_EQ(infos[2].type, "bool");
  EXPECT_EQ(infos[2].default_value, "true");
  EXPECT_EQ(infos[2].range, "true|false");
  EXPECT_EQ(infos[3].type, "uint64");
  EXPECT_EQ(infos[3].range, "(-inf, inf)");
}

TEST(ParamsTest, SetParamParsesAndStoresValues) {
  ExampleParams params;
  SetParam(params, "radius_m", "0.5", "config.json");
  SetParam(params, "n_iterations", "12", "config.json");
  SetParam(params, "robust", "false", "config.json");
  SetParam(params, "seed", "18446744073709551615", "config.json");
  EXPECT_FLOAT_EQ(params.radius_m, 0.5F);
  EXPECT_EQ(params.n_iterations, 12);
  EXPECT_FALSE(params.robust);
  EXPECT_EQ(params.seed, 18446744073709551615ULL);
  // Describe reflects the current values.
  EXPECT_EQ(DescribeParams(params)[1].default_value, "12");
}

// 0.2 as float (0.2F) lies above the double 0.2: the range's printed bounds are accepted.
struct BoundParams {
  static constexpr std::string_view kStage = "test.bounds";
  float ratio = 0.2F;
  template <class Visitor>
  void VisitFields(Visitor& v) {
    v("ratio", ratio, ParamRange{0.1, 0.2}, "a ratio");
  }
};

TEST(ParamsTest, AFloatAtItsRangesPrintedBoundIsAccepted) {
  BoundParams params;
  EXPECT_NO_THROW(CheckParamRanges(params));
  SetParam(params, "ratio", "0.1", "--set");
  EXPECT_FLOAT_EQ(params.ratio, 0.1F);
  SetParam(params, "ratio", "0.2", "--set");
  EXPECT_FLOAT_EQ(params.ratio, 0.2F);
  EXPECT_THROW(SetParam(params, "ratio", "0.2001", "--set"), Error);
  EXPECT_THROW(SetParam(params, "ratio", "0.0999", "--set"), Error);
}

TEST(ParamsTest, BadValuesAreErrorsNamingSourceFieldAndExpectation) {
  ExampleParams params;
  try {
    SetParam(params, "radius_m", "2", "--set");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "--set: test.example.radius_m: 2 is out of range; expected a value in [0, 1]");
  }
  try {
    SetParam(params, "n_iterations", "12.5", "cfg.json");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "cfg.json: test.example.n_iterations: '12.5' is not a valid int value");
  }
  try {
    SetParam(params, "radius", "0.1", "cfg.json");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(),
                 "cfg.json: test.example.radius: unknown parameter; expected one of radius_m, n_iterations, robust, seed");
  }
  EXPECT_THROW(SetParam(params, "radius_m", "nan", "x"), Error);
  EXPECT_THROW(SetParam(params, "robust", "yes", "x"), Error);
  // A failed set leaves the field untouched.
  EXPECT_FLOAT_EQ(params.radius_m, 0.02F);
}

}  // namespace
}  // namespace touchtrack
