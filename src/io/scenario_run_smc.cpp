// Scenario runs of the Smc controller (control/smc.hpp) for every joint count.
#include "ismc/control/smc.hpp"
#include "ismc/model/dispatch.hpp"
#include "scenario_internal.hpp"

namespace ismc::scenario_detail {

ScenarioResult run_smc(const Scenario& sc, const std::string& csv_path) {
  return with_dof(sc.dof(), [&](auto dof) {
    constexpr int N = decltype(dof)::value;
    return run_with<N, Smc<double, N>>(sc, csv_path);
  });
}

}  // namespace ismc::scenario_detail
