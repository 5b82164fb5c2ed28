#pragma once
/// @file
/// The IUST 6R arm of the paper (Section 5) as one constant table, the single definition of its numbers:
/// the host's built-in model (src/model/builtin_iust6r.cpp, `builtin_model("iust6r")`) is built from it in
/// double and the firmware's nominal model (firmware/app/config.hpp) in float. Standard DH rows of Table 1,
/// motors of Table 4 (u_s, w_nl).
///
/// Masses, centres of mass and inertias are not published; these are derived (full tables and reasoning in
/// docs/models.md, numbers from scripts/derive-iust6r.py). Each moving link is aluminium (2700 kg/m^3) and
/// carries the gearmotor of the next joint on that joint's axis; joint 1's gearmotor sits in the fixed base.
/// - Gearmotor mass rule: m = 0.5 kg + u_s / (50 N m/kg) (motor, potentiometer and flanges, plus a gearhead
///   rated at about half the stall torque at about 25 N m per kg of rated torque): 2.46 kg (joint 2),
///   8.14 kg (joint 3), 1.31 kg (joints 4-6). Shape: solid cylinder, length = 2 x diameter, 3500 kg/m^3.
/// - Link 1 (frame 1 at the shoulder, y1 = -z0 down the column, z1 = y0): round tube 110 x 5 mm from the
///   base housing (0.12 m) up to the shoulder, turntable disc 180 x 12 mm, gearmotor 2 on z1.
/// - Link 2: rectangular tube 80 x 40 x 4 mm (80 in the plane of motion, y2) along -x2, gearmotor 3 at the
///   elbow on z2. Link 3: 60 x 40 x 3 mm along -x3, gearmotor 4 on z3.
/// - Link 4: 50 x 40 x 3 mm bracket along -x4; gearmotor 5 on z4 beside the wrist centre (-z4 side, clear of
///   gearmotor 6). Link 5 (frame 5 at the wrist centre, z5 = tool axis): gearmotor 6 on z5 against the
///   flange, collar 72 x 5 x 40 mm. Link 6: tool flange, disc 63 x 10 mm, outer face at frame 6.
/// - Gravity check (script output): holding the arm at full reach (q5 = -90 deg) takes 42 % of u_s at joint 2
///   (48 % with 1 kg at the flange), 2-3 % at joint 3, 9-15 % at joint 4 and at most 7 % at joint 5, so the
///   motor lines of eq. (4.1) bind through their speed term (joint 2 has only that holding torque left at
///   52 % of w_nl), not statically. Nothing here is fitted to the paper's DLCC.
/// Joint limits: +-150 deg (the joint potentiometers of Section 5.2, taken as single-turn with about 300 deg
/// of travel), tightened where links collide:
/// q2 <= 45 deg (the stretched arm, reach 0.621 m, would reach the mounting plane 0.438 m below the shoulder),
/// |q3|, |q4| <= 135 deg (folded links touch), q5 <= 45 deg (at 90 deg the tool axis lies along link 4).
/// Speed limits: qd_limit = w_nl. Friction is not published: zero. Armature (reflected rotor inertia G^2 J_m)
/// is not published either; it is derived from a motor mechanical time constant tau_m = 10 ms, which is
/// G^2 J_m / (u_s / w_nl) whatever the gear: armature = tau_m u_s / w_nl (docs/models.md). Without it the
/// wrist's inertia (4e-5 kg m^2) against its back-EMF damping u_s / w_nl makes the sampled eq. (4.1) clip
/// unstable at a 1 ms sample.
///
/// Rounding: every derived quantity (angles in radians, the armature) is computed in double and then rounded
/// to S, so iust6r::params<float>() equals the host's double model cast to float bit for bit
/// (tests/firmware/model_table_test.cpp) and iust6r::params<double>() is the host's model
/// (tests/model/builtin_test.cpp).
///
/// MCU-safe: header-only, no heap, no exceptions, no I/O.

#include <cstddef>

#include "ismc/model/model.hpp"

namespace ismc::iust6r {

/// One joint and its link.
struct Row {
  double a, d, alpha_deg;               ///< Table 1 (mm converted to m; degrees)
  double us, wnl;                       ///< Table 4: stall torque (N m), no-load speed (rad/s)
  double q_min_deg, q_max_deg;          ///< joint limits (degrees), chosen above
  double m, cx, cy, cz;                 ///< derived: mass (kg), centre of mass in link frame i (m)
  double ixx, iyy, izz, ixy, ixz, iyz;  ///< derived: inertia about the centre of mass, link-frame axes (kg m^2)
};

inline constexpr int kJoints = 6;

inline constexpr Row kRows[kJoints] = {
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

/// Mechanical time constant of every gearmotor (s): armature = tau_m u_s / w_nl.
inline constexpr double kMotorTimeConstant = 0.01;

/// Gravitational acceleration along z0 (m/s^2).
inline constexpr double kGravityZ = -9.81;

/// Degrees to radians, in double (the host's model keeps this; S = float rounds it once).
constexpr double deg_to_rad(double deg) noexcept {
  constexpr double pi = 3.14159265358979323846;
  constexpr double k = pi / 180.0;
  return deg * k;
}

/// The model parameters in S (standard DH, gravity along -z0, no payload, no friction: none is published;
/// the armature from kMotorTimeConstant). Plain data: no heap.
template <typename S> ModelParams<S, kJoints> params() noexcept {
  ModelParams<S, kJoints> p;
  p.convention = DhConvention::standard;
  p.gravity = Vec3<S>(S(0), S(0), static_cast<S>(kGravityZ));
  for (int i = 0; i < kJoints; ++i) {
    const Row& w = kRows[i];
    LinkParams<S>& l = p.links[static_cast<std::size_t>(i)];
    l.a = static_cast<S>(w.a);
    l.d = static_cast<S>(w.d);
    l.alpha = static_cast<S>(deg_to_rad(w.alpha_deg));
    l.mass = static_cast<S>(w.m);
    l.com = Vec3<S>(static_cast<S>(w.cx), static_cast<S>(w.cy), static_cast<S>(w.cz));
    l.inertia << static_cast<S>(w.ixx), static_cast<S>(w.ixy), static_cast<S>(w.ixz),  //
        static_cast<S>(w.ixy), static_cast<S>(w.iyy), static_cast<S>(w.iyz),           //
        static_cast<S>(w.ixz), static_cast<S>(w.iyz), static_cast<S>(w.izz);
    l.q_min = static_cast<S>(deg_to_rad(w.q_min_deg));
    l.q_max = static_cast<S>(deg_to_rad(w.q_max_deg));
    l.qd_limit = static_cast<S>(w.wnl);
    l.stall_torque = static_cast<S>(w.us);
    l.no_load_speed = static_cast<S>(w.wnl);
    l.armature = static_cast<S>(kMotorTimeConstant * w.us / w.wnl);
  }
  return p;
}

}  // namespace ismc::iust6r
