#pragma once
/// @file
/// Joint-space inertia matrix M(q) of eq. (3.1) by the composite-rigid-body algorithm (Walker and Orin 1982),
/// with each joint's armature G^2 Jm on the diagonal. Result in data.M (both triangles filled).

#include <array>
#include <cstddef>

#include "ismc/kinematics/forward_kinematics.hpp"

namespace ismc {

namespace detail {

/// CRBA on the joint rotations already in data.R_rel (precondition: updated for the current q, e.g. by
/// update_joint_rotations or any algorithm run at this q). Uses data.crb_*; result in data.M.
template <typename S, int N> void mass_matrix_cached(const Model<S, N>& model, Data<S, N>& data) noexcept {
  // Composite bodies from the tip: mass m, first moment h and rotational inertia I, all about the joint-frame
  // origin. Child composite (m, h, I) of frame i+1 moves into frame i (rotation R, child origin at p):
  //   h' = R h + m p,   I' = R I R^T - m [p]x^2 - [p]x [R h]x - [R h]x [p]x.
  // With [a]x [b]x = b a^T - (a.b) 1 the shift terms are a symmetric rank-2 update: for u = m p / 2 + R h,
  //   -m [p]x^2 - [p]x [R h]x - [R h]x [p]x = 2 (p.u) 1 - (p u^T + u p^T).
  for (int i = 0; i < N; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const BodyInertia<S>& b = model.body(i);
    data.crb_mass[k] = b.mass;
    data.crb_h[k] = b.first_moment;
    data.crb_I[k] = b.inertia_origin;
  }
  for (int i = N - 1; i > 1; --i) {
    const auto k = static_cast<std::size_t>(i);
    const Mat3<S>& R = data.R_rel[k];
    const Vec3<S>& p = model.fixed(i).p;
    const S m = data.crb_mass[k];
    const Vec3<S> h = R * data.crb_h[k];
    const Vec3<S> u = (m / S(2)) * p + h;
    // R I R^T for symmetric I: T = R I, then the six distinct entries of T R^T.
    const Mat3<S>& I = data.crb_I[k];
    const Mat3<S> T = R * I;
    const S pu2 = S(2) * p.dot(u);
    Mat3<S>& Ip = data.crb_I[k - 1];
    for (int r = 0; r < 3; ++r)
      for (int c = r; c < 3; ++c) {
        const S v = T.row(r).dot(R.row(c)) - (p(r) * u(c) + u(r) * p(c)) + (r == c ? pu2 : S(0));
        Ip(r, c) += v;
        if (c != r) Ip(c, r) += v;
      }
    data.crb_mass[k - 1] += m;
    data.crb_h[k - 1] += m * p + h;
  }
  if constexpr (N > 1) {
    // Into frame 0 only I(2, 2) is needed, M(0, 0) being column 0's one entry (crb_*[0] keep body 0's own
    // mass and first moment): the same operations as above for that entry.
    const Mat3<S>& R = data.R_rel[1];
    const Vec3<S>& p = model.fixed(1).p;
    const S m = data.crb_mass[1];
    const Vec3<S> h = R * data.crb_h[1];
    const Vec3<S> u = (m / S(2)) * p + h;
    const Mat3<S> T = R * data.crb_I[1];
    data.crb_I[0](2, 2) += T.row(2).dot(R.row(2)) - (p(2) * u(2) + u(2) * p(2)) + S(2) * p.dot(u);
  }
  // Column i: the wrench (f, n about the origin of frame i) that gives composite body i a unit acceleration
  // about its joint axis z: f = z x h, n = I z. Carried back to every joint j < i and projected on its axis.
  // The loops run over j outside and the columns inside, so that the columns' independent chains of
  // transforms overlap instead of each waiting for its previous step.
  std::array<Vec3<S>, N> f, n;
  for (int i = 0; i < N; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const Vec3<S>& h = data.crb_h[k];
    f[k] = Vec3<S>(-h.y(), h.x(), S(0));
    n[k] = data.crb_I[k].col(2);
    data.M(i, i) = n[k].z() + model.armature()(i);
  }
  for (int j = N - 1; j > 1; --j) {
    const auto kj = static_cast<std::size_t>(j);
    const Mat3<S>& R = data.R_rel[kj];
    const Vec3<S>& p = model.fixed(j).p;
    for (int i = j; i < N; ++i) {
      const auto k = static_cast<std::size_t>(i);
      f[k] = R * f[k];
      n[k] = R * n[k] + p.cross(f[k]);
      data.M(j - 1, i) = n[k].z();
      data.M(i, j - 1) = n[k].z();
    }
  }
  if constexpr (N > 1) {
    // Row 0 needs only the z components of the last transfer: (R_1 n + p_1 x (R_1 f)).z, the same
    // operations as above for that component.
    const Mat3<S>& R = data.R_rel[1];
    const Vec3<S>& p = model.fixed(1).p;
    for (int i = 1; i < N; ++i) {
      const auto k = static_cast<std::size_t>(i);
      const Vec3<S> fr = R * f[k];
      const S v = (R * n[k] + p.cross(fr)).z();
      data.M(0, i) = v;
      data.M(i, 0) = v;
    }
  }
}

}  // namespace detail

template <typename S, int N>
const MatN<S, N>& mass_matrix(const Model<S, N>& model, Data<S, N>& data, const VecN<S, N>& q) noexcept {
  detail::update_joint_rotations(model, data, q);
  detail::mass_matrix_cached(model, data);
  return data.M;
}

}  // namespace ismc

// On the host, the double kernels of 1 to 7 joints are compiled once, in the library
// (src/dynamics/kernels_<N>.cpp), not in every file that calls them (build time, docs/PERFORMANCE.md).
#if defined(ISMC_EXTERN_TEMPLATES)
namespace ismc {
#define ISMC_EXTERN_MASS_MATRIX(N) \
  extern template void detail::mass_matrix_cached<double, N>(const Model<double, N>&, Data<double, N>&) noexcept; \
  extern template const MatN<double, N>& mass_matrix<double, N>(const Model<double, N>&, Data<double, N>&,        \
                                                                const VecN<double, N>&) noexcept;
ISMC_EXTERN_MASS_MATRIX(1)
ISMC_EXTERN_MASS_MATRIX(2)
ISMC_EXTERN_MASS_MATRIX(3)
ISMC_EXTERN_MASS_MATRIX(4)
ISMC_EXTERN_MASS_MATRIX(5)
ISMC_EXTERN_MASS_MATRIX(6)
ISMC_EXTERN_MASS_MATRIX(7)
#undef ISMC_EXTERN_MASS_MATRIX
}  // namespace ismc
#endif
