// The firmware's 6R model (firmware/app/config.hpp, model_params(): model/iust6r_table.hpp in float) against
// the host's built-in model (src/model/builtin_iust6r.cpp, the same table in double) cast to float: every
// number equal, and so the float models built from both are identical. Fails if either side rounds
// differently from the other.
#include <gtest/gtest.h>

#include <cstring>
#include <type_traits>

#include "../../firmware/app/config.hpp"
#include "ismc/model/builtin.hpp"

namespace ismc::firmware {
namespace {

template <typename A, typename B> bool same_bits(const A& a, const B& b) {
  static_assert(sizeof(A) == sizeof(B));
  return std::memcmp(&a, &b, sizeof(A)) == 0;
}

TEST(FirmwareModelTable, EqualsTheBuiltInIust6rInFloat) {
  const Model<float, 6> host = builtin_model("iust6r")->model<float, 6>();
  const ModelParams<float, 6> fw = model_params();
  const ModelParams<float, 6>& hp = host.params();
  EXPECT_EQ(fw.convention, hp.convention);
  EXPECT_TRUE(same_bits(fw.gravity, hp.gravity));
  for (int i = 0; i < 6; ++i) {
    const LinkParams<float>& a = fw.links[static_cast<std::size_t>(i)];
    const LinkParams<float>& b = hp.links[static_cast<std::size_t>(i)];
    SCOPED_TRACE(testing::Message() << "joint " << i + 1);
    EXPECT_EQ(a.a, b.a);
    EXPECT_EQ(a.d, b.d);
    EXPECT_EQ(a.alpha, b.alpha);
    EXPECT_EQ(a.theta_offset, b.theta_offset);
    EXPECT_EQ(a.mass, b.mass);
    EXPECT_TRUE(same_bits(a.com, b.com));
    EXPECT_TRUE(same_bits(a.inertia, b.inertia));
    EXPECT_EQ(a.q_min, b.q_min);
    EXPECT_EQ(a.q_max, b.q_max);
    EXPECT_EQ(a.qd_limit, b.qd_limit);
    EXPECT_EQ(a.stall_torque, b.stall_torque);
    EXPECT_EQ(a.no_load_speed, b.no_load_speed);
    EXPECT_EQ(a.armature, b.armature);
    EXPECT_EQ(a.viscous, b.viscous);
    EXPECT_EQ(a.coulomb, b.coulomb);
  }
  EXPECT_TRUE(same_bits(fw.base.R, hp.base.R));
  EXPECT_TRUE(same_bits(fw.tool.p, hp.tool.p));
  EXPECT_EQ(fw.payload.mass, hp.payload.mass);
  // Hence the derived model is the same too.
  const Model<float, 6> m(fw);
  for (int i = 0; i < 6; ++i) {
    EXPECT_TRUE(same_bits(m.fixed(i).R, host.fixed(i).R));
    EXPECT_TRUE(same_bits(m.body(i).inertia_origin, host.body(i).inertia_origin));
  }
}

TEST(FirmwareModelTable, DefaultCalibrationCoversTheJointLimits) {
  const ModelParams<float, 6> p = model_params();
  const Model<float, 6> m(p);
  const drive::AdcCalibration<float, 6> c = default_calibration(m);
  EXPECT_EQ(c.check(), -1);
  for (int i = 0; i < 6; ++i) {
    const drive::JointCalibration<float>& j = c.joint[i];
    const LinkParams<float>& l = p.links[static_cast<std::size_t>(i)];
    // Both limits read as valid angles; the converter's ends (a broken wire, a short) do not.
    EXPECT_TRUE(j.valid(drive::angle_to_count(j, l.q_min, 4095))) << i;
    EXPECT_TRUE(j.valid(drive::angle_to_count(j, l.q_max, 4095))) << i;
    EXPECT_FALSE(j.valid(0)) << i;
    EXPECT_FALSE(j.valid(4095)) << i;
  }
}

TEST(FirmwareModelTable, DefaultGainsAreValid) { EXPECT_EQ(default_params().validate(), Status::ok); }

// The build-time choice (ISMC_FW_CONTROLLER, resolved through control/registry.hpp): the host's tests see the
// default, ISMC with the gains of Table 6 (lambda 10, f_b 100 on joints 1-4 and 150 on 5-6, alpha 2, beta 10,
// gamma 0.01, eps 0.5), in float exactly as written.
TEST(FirmwareConfig, DefaultLawIsIsmcWithTheGainsOfTable6) {
  static_assert(kControllerType == ControllerType::ismc);
  static_assert(std::is_same_v<Controller, Ismc<float, 6>>);
  EXPECT_STREQ(Controller::kName, law_info(kControllerType).name);
  const Controller::Params p = default_params();
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(p.lambda(i), 10.0f) << i;
    EXPECT_EQ(p.f_b(i), i < 4 ? 100.0f : 150.0f) << i;
    EXPECT_EQ(p.alpha(i), 2.0f) << i;
    EXPECT_EQ(p.beta(i), 10.0f) << i;
    EXPECT_EQ(p.gamma(i), 0.01f) << i;
    EXPECT_EQ(p.eps(i), 0.5f) << i;
  }
}

TEST(FirmwareConfig, EveryKeywordAndStableNameOfTheRegistryIsAChoice) {
  for (const LawInfo& l : kLaws) {
    EXPECT_TRUE(choose_law(l.keyword).found) << l.keyword;
    EXPECT_EQ(choose_law(l.keyword).type, l.type) << l.keyword;
    EXPECT_EQ(choose_law(l.name).type, l.type) << l.name;
  }
  EXPECT_FALSE(choose_law("no_such_law").found);
}

}  // namespace
}  // namespace ismc::firmware
