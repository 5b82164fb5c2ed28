#pragma once
/// @file
/// Compile-time configuration of the firmware application: the controller type, its default gains, the
/// default potentiometer calibration. Everything here can be changed at run time
/// over the link (set_param, set_calibration, start) except the controller type and the robot model.

#include <cstdint>

#include "iust6r_model.hpp"
#include "ismc/control/boundary_layer_smc.hpp"
#include "ismc/control/computed_torque.hpp"
#include "ismc/control/ismc.hpp"
#include "ismc/control/pd_gravity.hpp"
#include "ismc/control/smc.hpp"
#include "ismc/drive/adc.hpp"

/// Which controller the images run, chosen at build time (firmware/CMakeLists.txt, ISMC_FW_CONTROLLER):
/// 0 ISMC (the default, eq. (3.3)-(3.4)), 1 PD + gravity, 2 computed torque, 3 SMC (eq. (2.22)),
/// 4 boundary-layer SMC. The host's tests of the firmware (tests/firmware) expect the default.
#ifndef ISMC_FW_CONTROLLER_ID
#define ISMC_FW_CONTROLLER_ID 0
#endif

namespace ismc::firmware {

/// The controller the images run (any JointController with Scalar float and dof 6 fits the application).
#if ISMC_FW_CONTROLLER_ID == 0
using Controller = Ismc<float, 6>;
#elif ISMC_FW_CONTROLLER_ID == 1
using Controller = PdGravity<float, 6>;
#elif ISMC_FW_CONTROLLER_ID == 2
using Controller = ComputedTorque<float, 6>;
#elif ISMC_FW_CONTROLLER_ID == 3
using Controller = Smc<float, 6>;
#elif ISMC_FW_CONTROLLER_ID == 4
using Controller = BoundaryLayerSmc<float, 6>;
#else
#error "ISMC_FW_CONTROLLER_ID must be 0 to 4"
#endif

/// ISMC: the gains of the paper's 6R tracking case (Table 6): lambda = 10, f_b = 100 (joints 1-4) and 150
/// (5-6), alpha = 2, beta = 10, gamma = 0.01; eps at its default 0.5. The other controllers (chosen for
/// measurements) start from their parameter tables' defaults; every gain can be set over the link.
inline Controller::Params default_params() noexcept {
  Controller::Params p;
#if ISMC_FW_CONTROLLER_ID == 0
  p.lambda.setConstant(10.0f);
  p.f_b << 100.0f, 100.0f, 100.0f, 100.0f, 150.0f, 150.0f;
  p.alpha.setConstant(2.0f);
  p.beta.setConstant(10.0f);
  p.gamma.setConstant(0.01f);
#endif
  return p;
}

/// Margin beyond each joint limit inside which an ADC reading is still taken as an angle (rad, 5 degrees).
inline constexpr float kAdcMarginRad = 0.0872664626f;

/// Default potentiometer calibration: a 12-bit reading spread over [-pi, pi] (as the simulator's default
/// sensor model), valid within the joint limits plus kAdcMarginRad.
inline drive::AdcCalibration<float, 6> default_calibration(const ModelParams<float, 6>& m) noexcept {
  drive::AdcCalibration<float, 6> c;
  constexpr float pi = 3.14159265358979323846f;
  for (int i = 0; i < 6; ++i) {
    const LinkParams<float>& l = m.links[static_cast<std::size_t>(i)];
    c.joint[i] = drive::linear_calibration<float>(-pi, pi, 12, l.q_min - kAdcMarginRad, l.q_max + kAdcMarginRad);
  }
  return c;
}

}  // namespace ismc::firmware
