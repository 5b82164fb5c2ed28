// Running a scenario: dispatch on the controller type; each type's runs (every joint count) are compiled in
// their own translation unit, scenario_run_<type>.cpp.
#include <stdexcept>

#include "ismc/io/scenario.hpp"
#include "scenario_internal.hpp"

namespace ismc {

ScenarioResult run_scenario(const Scenario& sc, const std::string& csv_path) {
  switch (sc.controller) {
    case ControllerType::pd: return scenario_detail::run_pd(sc, csv_path);
    case ControllerType::ctc: return scenario_detail::run_ctc(sc, csv_path);
    case ControllerType::smc: return scenario_detail::run_smc(sc, csv_path);
    case ControllerType::bl_smc: return scenario_detail::run_bl_smc(sc, csv_path);
    case ControllerType::ismc: return scenario_detail::run_ismc(sc, csv_path);
  }
  throw std::logic_error("run_scenario: unknown controller type");
}

}  // namespace ismc
