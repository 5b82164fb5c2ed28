// The parameter tables: well formed, defaults inside their ranges, the paper's values as defaults where the
// paper gives them (Section 6.1), lookup and setting by name with refusal of bad names, joints and values.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <string>

#include "ismc/control/adaptive_smc.hpp"
#include "ismc/control/boundary_layer_smc.hpp"
#include "ismc/control/computed_torque.hpp"
#include "ismc/control/ismc.hpp"
#include "ismc/control/pd_gravity.hpp"
#include "ismc/control/smc.hpp"
#include "ismc/control/super_twisting.hpp"

namespace ismc {
namespace {

template <typename P> class ParamTable : public ::testing::Test {};
using AllParams = ::testing::Types<PdGravityParams<double, 2>, ComputedTorqueParams<double, 6>, SmcParams<double, 2>,
                                   BoundaryLayerSmcParams<double, 6>, IsmcParams<double, 6>, IsmcParams<float, 6>,
                                   SuperTwistingParams<double, 2>, SuperTwistingParams<float, 6>,
                                   AdaptiveSmcParams<double, 6>, AdaptiveSmcParams<float, 2>>;
TYPED_TEST_SUITE(ParamTable, AllParams);

TYPED_TEST(ParamTable, IsWellFormedAndTheDefaultsAreValid) {
  std::set<std::string> names;
  for (const auto& d : param_table<TypeParam>) {
    EXPECT_TRUE(names.insert(d.name).second) << "duplicate " << d.name;
    EXPECT_GT(std::string(d.unit).size(), 0u);
    EXPECT_GT(std::string(d.doc).size(), 10u);
    EXPECT_LT(d.min, d.max);
    EXPECT_TRUE(d.admits(d.default_value)) << d.name;
    EXPECT_FALSE(d.admits(std::numeric_limits<double>::quiet_NaN()));
    EXPECT_FALSE(d.admits(std::numeric_limits<double>::infinity()));
    EXPECT_FALSE(d.admits(d.max * 2.0));
    EXPECT_EQ(d.admits(d.min), !d.min_open);
    // The default is on every joint of a default-constructed struct.
    const TypeParam p;
    EXPECT_TRUE(((p.*d.member).array() == static_cast<typename TypeParam::Scalar>(d.default_value)).all());
    EXPECT_EQ(find_param<TypeParam>(d.name), &d);
  }
  EXPECT_EQ(names.size(), param_count<TypeParam>());
  EXPECT_EQ(TypeParam{}.validate(), Status::ok);
  EXPECT_EQ(find_param<TypeParam>("no_such_parameter"), nullptr);
}

TYPED_TEST(ParamTable, SetParamChecksNameJointAndRange) {
  using S = typename TypeParam::Scalar;
  for (const auto& d : param_table<TypeParam>) {
    TypeParam p;
    // A choice row takes an option's index (its last one), a number row a value inside its range.
    const double v = d.choices != nullptr ? d.max : (d.min_open || d.min > 0.0 ? d.min + 0.75 : 0.75);
    ASSERT_TRUE(set_param(p, d.name, 1, v).ok()) << d.name;
    EXPECT_EQ((p.*d.member)(1), S(v));
    EXPECT_EQ((p.*d.member)(0), S(d.default_value));
    ASSERT_TRUE(set_param(p, d.name, -1, v).ok());
    EXPECT_TRUE(((p.*d.member).array() == S(v)).all());
    const TypeParam before = p;
    for (double bad : {d.max * 10.0, d.min - 1.0, std::numeric_limits<double>::quiet_NaN()}) {
      const ParamCheck c = set_param(p, d.name, 0, bad);
      EXPECT_FALSE(c.ok());
      EXPECT_EQ(c.status, std::isnan(bad) ? Status::non_finite_input : Status::invalid_parameter);
      EXPECT_STREQ(c.name, d.name);
      EXPECT_EQ(c.min, d.min);
      EXPECT_EQ(c.max, d.max);
      EXPECT_EQ((p.*d.member), (before.*d.member)) << "nothing written on refusal";
    }
    EXPECT_EQ(set_param(p, d.name, TypeParam::dof, v).status, Status::invalid_parameter);
    EXPECT_EQ(set_param(p, d.name, -2, v).status, Status::invalid_parameter);
  }
  TypeParam p;
  const ParamCheck c = set_param(p, "no_such_parameter", 0, 1.0);
  EXPECT_EQ(c.status, Status::invalid_parameter);
  EXPECT_EQ(c.name, nullptr);
}

TEST(ParamTable, FloatStorageRefusesValuesThatOverflowFloat) {
  IsmcParams<float, 2> p;
  // 1e6 is the range's top; beyond float's range is refused as out of range before any conversion, and a
  // positive value that rounds to 0 in float is refused where the bound is open (eps > 0).
  EXPECT_TRUE(set_param(p, "f_b", 0, 1e6).ok());
  EXPECT_EQ(set_param(p, "f_b", 0, 1e300).status, Status::invalid_parameter);
  EXPECT_EQ(set_param(p, "eps", 0, 1e-60).status, Status::invalid_parameter);
  EXPECT_EQ(p.eps(0), 0.5f);
}

// A choice row's value beyond long long's range was converted to long long before the range check (undefined
// behaviour; the firmware fuzz target sent 5.9e20 for "discretization" in a set_param frame). The range comes
// first now: such a value is refused, and the UBSan tree sees no conversion.
TEST(ParamTable, AChoiceFarOutOfRangeIsRefusedBeforeAnyConversion) {
  IsmcParams<float, 6> p;
  for (const double v : {5.90309e20, -5.90309e20, 1e300, 9.3e18, 0.5, 2.0})
    EXPECT_EQ(set_param(p, "discretization", 0, v).status, Status::invalid_parameter) << v;
  EXPECT_TRUE(set_param(p, "discretization", 0, 1.0).ok());
  EXPECT_EQ(p.discretization(0), 1.0f);
}

TEST(ParamTable, DefaultsAreThePapersTwoLinkGains) {
  // Section 6.1: SMC K = 10, lambda = 2; ISMC f_b = 250, alpha = 50, beta = 500, gamma = 10, eps = 0.5,
  // lambda = 2.
  const SmcParams<double, 2> smc;
  EXPECT_TRUE((smc.k.array() == 10.0).all());
  EXPECT_TRUE((smc.lambda.array() == 2.0).all());
  // With the bound's defaults (f_b = eta = 0, beta = 1) the bound of eq. (2.21) is 0: K = k.
  EXPECT_TRUE((smc.f_b.array() == 0.0).all() && (smc.eta.array() == 0.0).all() && (smc.beta.array() == 1.0).all());
  const IsmcParams<double, 2> ismc;
  EXPECT_TRUE((ismc.f_b.array() == 250.0).all());
  EXPECT_TRUE((ismc.alpha.array() == 50.0).all());
  EXPECT_TRUE((ismc.beta.array() == 500.0).all());
  EXPECT_TRUE((ismc.gamma.array() == 10.0).all());
  EXPECT_TRUE((ismc.eps.array() == 0.5).all());
  EXPECT_TRUE((ismc.lambda.array() == 2.0).all());
}

TEST(ParamTable, BoundaryLayerReusesTheSmcRows) {
  using B = BoundaryLayerSmcParams<double, 2>;
  using P = SmcParams<double, 2>;
  ASSERT_EQ(param_count<B>(), param_count<P>() + 1);
  for (std::size_t i = 0; i < param_count<P>(); ++i) {
    EXPECT_STREQ(param_table<B>[i].name, param_table<P>[i].name);
    EXPECT_EQ(param_table<B>[i].default_value, param_table<P>[i].default_value);
  }
  B b;
  ASSERT_TRUE(set_param(b, "lambda", 0, 3.0).ok());
  EXPECT_EQ(b.lambda(0), 3.0);
  EXPECT_EQ(find_param<B>("phi")->min_open, true);
}

TEST(ParamTable, CheckNamesTheFirstOffender) {
  IsmcParams<double, 6> p;
  p.eps(4) = 0.0;   // eps must be > 0
  p.gamma(2) = -1;  // earlier in the table order than eps
  const ParamCheck c = p.check();
  EXPECT_EQ(c.status, Status::invalid_parameter);
  EXPECT_STREQ(c.name, "gamma");
  EXPECT_EQ(c.joint, 2);
  EXPECT_EQ(c.value, -1.0);
  p.gamma(2) = 1;
  const ParamCheck e = p.check();
  EXPECT_STREQ(e.name, "eps");
  EXPECT_EQ(e.joint, 4);
  EXPECT_TRUE(e.min_open);
}

/// The markdown row docs/controllers.md must hold for a descriptor.
template <typename P> std::string doc_row(const ParamInfo<P>& d) {
  char buf[512];
  std::snprintf(buf, sizeof buf, "| `%s` | %s | %s%g, %g] | %g | %s |", d.name, d.unit, d.min_open ? "(" : "[", d.min,
                d.max, d.default_value, d.doc);
  return buf;
}

template <typename P> void expect_documented(const std::string& doc, const std::string& section) {
  const std::size_t at = doc.find(section);
  ASSERT_NE(at, std::string::npos) << section;
  const std::size_t end = doc.find("\n### ", at + 1);
  const std::string body = doc.substr(at, end == std::string::npos ? std::string::npos : end - at);
  for (const auto& d : param_table<P>) {
    EXPECT_EQ(std::string(d.doc).find('|'), std::string::npos) << "a '|' breaks the markdown table";
    EXPECT_NE(body.find(doc_row(d)), std::string::npos) << section << " lacks the row\n" << doc_row(d);
  }
}

TEST(ParamTable, DocsListTheSameRows) {
  std::ifstream f(std::string(ISMC_SOURCE_DIR) + "/docs/controllers.md");
  ASSERT_TRUE(f.good());
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string doc = ss.str();
  expect_documented<PdGravityParams<double, 1>>(doc, "(`pd_gravity.hpp`)\n");
  expect_documented<ComputedTorqueParams<double, 1>>(doc, "(`computed_torque.hpp`)\n");
  expect_documented<SmcParams<double, 1>>(doc, "(`smc.hpp`)");
  expect_documented<BoundaryLayerSmcParams<double, 1>>(doc, "(`boundary_layer_smc.hpp`)\n");
  expect_documented<IsmcParams<double, 1>>(doc, "(`ismc.hpp`)");
  expect_documented<SuperTwistingParams<double, 1>>(doc, "(`super_twisting.hpp`)");
  expect_documented<AdaptiveSmcParams<double, 1>>(doc, "(`adaptive_smc.hpp`)");
}

}  // namespace
}  // namespace ismc
