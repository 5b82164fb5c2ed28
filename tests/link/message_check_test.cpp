// Field checks of the target -> host messages (link/message_check.hpp): a value the protocol does not allow is
// named; what a firmware sends passes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "ismc/link/message_check.hpp"

namespace ismc::link {
namespace {

TEST(MessageCheck, PilDutiesAtTheBoundsPassAndJustBeyondAreNamed) {
  PilDuties d;
  d.state = static_cast<std::uint8_t>(SafetyState::running);
  for (int i = 0; i < kJoints; ++i) d.duty[i] = i % 2 == 0 ? 1.0f : -1.0f;  // eq. (4.1) clips to exactly +-1
  d.fault = static_cast<std::uint8_t>(kFaultCount - 1);
  d.status = static_cast<std::uint8_t>(Status::invalid_parameter);
  EXPECT_FALSE(check_fields(d));
  d.duty[4] = std::nextafter(1.0f, 2.0f);
  const FieldError e = check_fields(d);
  EXPECT_STREQ(e.field, "duty");
  EXPECT_EQ(e.joint, 4);
  d.duty[4] = 0.0f;
  d.tau[0] = -std::numeric_limits<float>::infinity();
  EXPECT_STREQ(check_fields(d).field, "tau");
  EXPECT_STREQ(check_fields(d).expected, "a finite value");
}

TEST(MessageCheck, AckHelloAndFaultReportFieldsOffTheProtocolAreNamed) {
  Ack a;
  EXPECT_FALSE(check_fields(a));
  a.result = static_cast<Result>(6);
  EXPECT_STREQ(check_fields(a).field, "result");
  a = Ack{};
  a.joint = 6;
  EXPECT_STREQ(check_fields(a).field, "joint");
  HelloReply h;
  detail::set_name(h.controller, sizeof h.controller, "ismc");
  EXPECT_FALSE(check_fields(h));
  h.controller[2] = '\x01';
  EXPECT_STREQ(check_fields(h).field, "controller");
  std::memset(h.controller, 'a', sizeof h.controller);  // no NUL
  EXPECT_STREQ(check_fields(h).field, "controller");
  FaultReport r;
  r.fault = static_cast<std::uint8_t>(Fault::link_timeout);
  EXPECT_FALSE(check_fields(r));
  r.fault = 0;
  EXPECT_STREQ(check_fields(r).field, "fault");
  r.fault = 2;
  r.state = static_cast<std::uint8_t>(SafetyState::running);
  EXPECT_STREQ(check_fields(r).field, "state");
}

}  // namespace
}  // namespace ismc::link
