// Scenario runs of the BoundaryLayerSmc controller (control/boundary_layer_smc.hpp) for every joint count.
#include "ismc/control/boundary_layer_smc.hpp"
#include "ismc/model/dispatch.hpp"
#include "scenario_internal.hpp"

namespace ismc::scenario_detail {

ScenarioResult run_bl_smc(const Scenario& sc, const std::string& csv_path) {
  return with_dof(sc.dof(), [&](auto dof) {
    constexpr int N = decltype(dof)::value;
    return run_with<N, BoundaryLayerSmc<double, N>>(sc, csv_path);
  });
}

}  // namespace ismc::scenario_detail
