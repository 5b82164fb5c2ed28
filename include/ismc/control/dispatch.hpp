#pragma once
/// @file
/// The host's one dispatch from a run-time (law, joint count) to a controller class: visit_controller() of the
/// registry (control/registry.hpp) and model/dispatch.hpp's with_dof(). Host-only (an unsupported joint count
/// throws std::invalid_argument); the firmware picks its law at build time with law_entry_t<>.

#include <type_traits>
#include <utility>

#include "ismc/control/registry.hpp"
#include "ismc/model/dispatch.hpp"

namespace ismc {

/// Calls f(std::type_identity<C>{}) with C the controller class of law t for scalar S and dof joints, and
/// returns what it returns (the same type for every law and joint count).
template <typename S, typename F> decltype(auto) visit_controller(ControllerType t, int dof, F&& f) {
  return visit_law(t, [&](auto law) -> decltype(auto) {
    return with_dof(dof, [&](auto n) -> decltype(auto) {
      using C = typename decltype(law)::template controller<S, decltype(n)::value>;
      return f(std::type_identity<C>{});
    });
  });
}

}  // namespace ismc
