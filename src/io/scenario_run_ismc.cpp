// Scenario runs of the Ismc controller (control/ismc.hpp) for every joint count.
#include "ismc/control/ismc.hpp"
#include "ismc/model/dispatch.hpp"
#include "scenario_internal.hpp"

namespace ismc::scenario_detail {

ScenarioResult run_ismc(const Scenario& sc, const std::string& csv_path) {
  return with_dof(sc.dof(), [&](auto dof) {
    constexpr int N = decltype(dof)::value;
    return run_with<N, Ismc<double, N>>(sc, csv_path);
  });
}

}  // namespace ismc::scenario_detail
