#pragma once
/// @file
/// The IUST 6R arm as a constant table for the firmware: the same numbers as the host's built-in model
/// (src/model/builtin_iust6r.cpp: DH rows of Table 1, motors of Table 4, the derived inertias of
/// docs/models.md), transcribed by hand into this table. Each value is written as the same decimal literal
/// as on the host and rounded to float at compile time, so the float model equals
/// builtin_model("iust6r")->model<float, 6>() bit for bit; tests/firmware/model_table_test.cpp checks that
/// (and fails when either side changes without the other).
/// Header-only and host-compilable; no heap (ModelParams is plain data).

#include "ismc/model/model.hpp"

namespace ismc::firmware {

struct Iust6rRow {
  double a, d, alpha_deg;               // Table 1 (m, m, degrees)
  double us, wnl;                       // Table 4: stall torque (N m), no-load speed (rad/s)
  double q_min_deg, q_max_deg;          // joint limits (degrees)
  double m, cx, cy, cz;                 // mass (kg), centre of mass in link frame i (m)
  double ixx, iyy, izz, ixy, ixz, iyz;  // inertia about the centre of mass, link-frame axes (kg m^2)
};

inline constexpr Iust6rRow kIust6rRows[6] = {
    {0.0, 0.438, -90, 114, 1.3, -150, 150, 4.7006, 0.0, 0.102625, 0.0, 0.0878182, 0.0129477, 0.0839206, 0.0, 0.0,
     0.0},
    {0.2515, 0.0, 0, 98, 1.04, -150, 45, 8.75243, -0.00874156, 0.0, 0.0, 0.0425299, 0.0542062, 0.025871, 0.0, 0.0,
     0.0},
    {0.125, 0.0, 0, 382.2, 0.73, -135, 135, 1.49835, -0.00793998, 0.0, 0.0, 0.00212866, 0.00293318, 0.00161714, 0.0,
     0.0, 0.0},
    {0.092, 0.0, 90, 40.4, 0.9, -135, 135, 1.43319, -0.00401823, 0.0, -0.084827, 0.00304898, 0.00333551, 0.00100139,
     0.0, 0.000488511, 0.0},
    {0.0, 0.0, -90, 40.4, 0.9, -150, 45, 1.4216, 0.0, 0.0, 0.0774825, 0.00225117, 0.00225117, 0.000755829, 0.0, 0.0,
     0.0},
    {0.0, 0.1528, 0, 40.4, 0.9, -150, 150, 0.0841656, 0.0, 0.0, -0.005, 2.15797e-05, 2.15797e-05, 4.17567e-05, 0.0,
     0.0, 0.0},
};

/// Degrees to radians in double, then to float: the host computes alpha_deg * (pi / 180) in double and its
/// cast<float>() rounds that; this gives the same float.
constexpr float deg_to_float_rad(double deg) noexcept {
  constexpr double pi = 3.14159265358979323846;
  constexpr double k = pi / 180.0;
  return static_cast<float>(deg * k);
}

/// Mechanical time constant of every gearmotor (s): armature = tau_m u_s / w_nl, computed in double as on the
/// host and then rounded (docs/models.md).
inline constexpr double kIust6rMotorTimeConstant = 0.01;

/// The model parameters in float (standard DH, gravity -9.81 m/s^2 along z0, no payload, no friction: none is
/// published; the armature derived from kIust6rMotorTimeConstant).
inline ModelParams<float, 6> iust6r_params() noexcept {
  ModelParams<float, 6> p;
  p.convention = DhConvention::standard;
  p.gravity = Vec3<float>(0.0f, 0.0f, static_cast<float>(-9.81));
  for (int i = 0; i < 6; ++i) {
    const Iust6rRow& w = kIust6rRows[i];
    LinkParams<float>& l = p.links[static_cast<std::size_t>(i)];
    l.a = static_cast<float>(w.a);
    l.d = static_cast<float>(w.d);
    l.alpha = deg_to_float_rad(w.alpha_deg);
    l.mass = static_cast<float>(w.m);
    l.com = Vec3<float>(static_cast<float>(w.cx), static_cast<float>(w.cy), static_cast<float>(w.cz));
    l.inertia << static_cast<float>(w.ixx), static_cast<float>(w.ixy), static_cast<float>(w.ixz),  //
        static_cast<float>(w.ixy), static_cast<float>(w.iyy), static_cast<float>(w.iyz),           //
        static_cast<float>(w.ixz), static_cast<float>(w.iyz), static_cast<float>(w.izz);
    l.q_min = deg_to_float_rad(w.q_min_deg);
    l.q_max = deg_to_float_rad(w.q_max_deg);
    l.qd_limit = static_cast<float>(w.wnl);
    l.stall_torque = static_cast<float>(w.us);
    l.no_load_speed = static_cast<float>(w.wnl);
    l.armature = static_cast<float>(kIust6rMotorTimeConstant * w.us / w.wnl);
  }
  return p;
}

}  // namespace ismc::firmware
