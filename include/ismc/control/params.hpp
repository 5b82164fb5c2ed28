#pragma once
/// @file
/// Parameter descriptors (CONVENTIONS.md, "Parameters"): every controller parameter is a per-joint vector
/// member of its Params struct, declared once in a constexpr table with its name, unit, valid range,
/// default and a one-line meaning. The same table
/// - gives the defaults (a default-constructed Params holds them on every joint),
/// - validates (check_params names the offending parameter, joint, value and range),
/// - lets a loader or a command link set any parameter by name (set_param),
/// - and documents the parameters (docs/controllers.md lists the same rows).
/// A row may be a *choice* (ParamInfo::choices, e.g. the discretisation of the sliding laws): its value is the
/// index 0, 1, ... of one of its named options, stored as a number like every other parameter, so that the link
/// and the firmware set it as they set a gain; a scenario file names the option ("implicit").
/// Header-only, no heap, usable on the microcontroller; ranges and defaults are stored as double.

#include <array>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <string_view>
#include <type_traits>

#include "ismc/core/status.hpp"
#include "ismc/core/types.hpp"

namespace ismc {

/// Descriptor of one per-joint parameter of a Params struct P.
template <typename P> struct ParamInfo {
  const char* name;      ///< key in scenario files and on the link, e.g. "lambda"
  const char* unit;      ///< SI unit, e.g. "1/s", "rad/s^2"; "1" for a pure number
  double min;            ///< lower bound of the valid range
  double max;            ///< upper bound of the valid range (inclusive)
  bool min_open;         ///< true: value must be > min; false: >= min
  double default_value;  ///< default on every joint
  const char* doc;       ///< one-line meaning
  VecN<typename P::Scalar, P::dof> P::*member;
  /// A choice row: the names of the options 0, 1, ..., max, ended by a null pointer (min is 0, max the last
  /// index, the unit "1"); null for a number.
  const char* const* choices = nullptr;

  /// Whether v is finite and inside the valid range (for a choice: one of its indices).
  constexpr bool admits(double v) const noexcept {
    if (!(v - v == 0.0)) return false;  // NaN or infinity (constexpr-friendly isfinite)
    if (min_open ? !(v > min) : !(v >= min)) return false;
    if (!(v <= max)) return false;
    // A choice's index is a whole number; checked after the range, so that the conversion is defined (a value
    // beyond long long's range is undefined behaviour: found by the firmware fuzz target with 5.9e20).
    return choices == nullptr || static_cast<double>(static_cast<long long>(v)) == v;
  }
  /// The option named `text` of a choice row, as its index in `index`; false (index unchanged) if none is.
  constexpr bool find_choice(std::string_view text, double& index) const noexcept {
    if (choices == nullptr) return false;
    for (int i = 0; choices[i] != nullptr; ++i)
      if (text == choices[i]) {
        index = i;
        return true;
      }
    return false;
  }
  /// The name of option v of a choice row, or null (a number row, or v not an index of it).
  constexpr const char* choice_name(double v) const noexcept {
    if (choices == nullptr || !admits(v)) return nullptr;
    return choices[static_cast<int>(v)];
  }
};

/// The descriptor of a base-class parameter, re-targeted to a derived Params struct (a Params that extends
/// another reuses its rows instead of declaring them twice).
template <typename To, typename From> constexpr ParamInfo<To> rebase(const ParamInfo<From>& d) noexcept {
  static_assert(std::is_base_of_v<From, To>, "rebase: To must derive from From");
  return ParamInfo<To>{d.name, d.unit, d.min, d.max, d.min_open, d.default_value, d.doc, d.member, d.choices};
}

/// Result of a parameter check: ok, or the first offending parameter and joint.
struct ParamCheck {
  Status status = Status::ok;  ///< ok, non_finite_input (NaN or infinity) or invalid_parameter
  const char* name = nullptr;  ///< offending parameter (null with invalid_parameter: unknown name or joint)
  const char* unit = nullptr;
  int joint = -1;              ///< 0-based joint index (-1: not joint-specific)
  double value = 0.0;          ///< the refused value
  double min = 0.0, max = 0.0;
  bool min_open = false;
  constexpr bool ok() const noexcept { return status == Status::ok; }
};

/// A Params struct: per-joint vectors described by a constexpr table, with validate().
template <typename P>
concept ControllerParams = requires(const P& p) {
  typename P::Scalar;
  { P::dof } -> std::convertible_to<int>;
  { P::table() };
  { P::table().size() } -> std::convertible_to<std::size_t>;
  { p.validate() } noexcept -> std::same_as<Status>;
};

/// The descriptor table of P as a static object (so pointers into it stay valid); iterate it to enumerate a
/// controller's parameters generically.
template <typename P> inline constexpr auto param_table = P::table();

/// Number of parameters of P (each a vector of P::dof values).
template <typename P> constexpr std::size_t param_count() noexcept { return param_table<P>.size(); }

/// Descriptor of the parameter of that name, or null.
template <typename P> constexpr const ParamInfo<P>* find_param(std::string_view name) noexcept {
  for (const auto& d : param_table<P>)
    if (name == d.name) return &d;
  return nullptr;
}

/// Sets every parameter of p to its default on every joint.
template <typename P> void set_defaults(P& p) noexcept {
  using S = typename P::Scalar;
  for (const auto& d : P::table()) (p.*d.member).setConstant(S(d.default_value));
}

/// Checks every parameter of p against its range; returns the first failure (table order, then joint).
template <typename P> ParamCheck check_params(const P& p) noexcept {
  for (const auto& d : P::table()) {
    const auto& v = p.*d.member;
    for (int j = 0; j < P::dof; ++j) {
      const double x = static_cast<double>(v(j));
      if (d.admits(x)) continue;
      ParamCheck c;
      c.status = std::isfinite(x) ? Status::invalid_parameter : Status::non_finite_input;
      c.name = d.name;
      c.unit = d.unit;
      c.joint = j;
      c.value = x;
      c.min = d.min;
      c.max = d.max;
      c.min_open = d.min_open;
      return c;
    }
  }
  return ParamCheck{};
}

/// Sets parameter `name` of joint `joint` (0-based; -1 for every joint) to value, after checking the name,
/// the joint index and the range. Nothing is written unless the result is ok.
template <typename P> ParamCheck set_param(P& p, std::string_view name, int joint, double value) noexcept {
  using S = typename P::Scalar;
  ParamCheck c;
  const ParamInfo<P>* d = find_param<P>(name);
  if (d == nullptr || joint < -1 || joint >= P::dof) {
    c.status = Status::invalid_parameter;
    c.name = d != nullptr ? d->name : nullptr;
    c.joint = joint;
    c.value = value;
    return c;
  }
  // The range first (it also keeps the conversion to S defined), then the value as it will be stored (a
  // tiny positive double that rounds to 0 in float is refused for an open lower bound).
  const bool in_range = d->admits(value);
  if (!in_range || !d->admits(static_cast<double>(S(value)))) {
    c.status = in_range || std::isfinite(value) ? Status::invalid_parameter : Status::non_finite_input;
    c.name = d->name;
    c.unit = d->unit;
    c.joint = joint;
    c.value = value;
    c.min = d->min;
    c.max = d->max;
    c.min_open = d->min_open;
    return c;
  }
  auto& v = p.*(d->member);
  if (joint < 0)
    v.setConstant(S(value));
  else
    v(joint) = S(value);
  return c;
}

}  // namespace ismc
