#include "app/app.hpp"

namespace ismc::firmware {

const Model<float, 6>& model() noexcept {
  static const Model<float, 6> m(model_params());
  return m;
}

App& app() noexcept {
  static App a(model(), default_params(), default_calibration(model()));
  return a;
}

}  // namespace ismc::firmware
