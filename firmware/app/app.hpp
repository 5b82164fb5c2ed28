#pragma once
/// @file
/// The one application object of an image: the Firmware template instantiated with the configured
/// controller, on the image's one robot model, with the default gains and calibration (config.hpp).

#include "config.hpp"
#include "firmware.hpp"

namespace ismc::firmware {

using App = Firmware<Controller>;

/// The image's robot model (model_params()), built on first use in static storage; the application and its
/// controller refer to it.
const Model<float, 6>& model() noexcept;

/// Built on first use (after hal::init()), in static storage.
App& app() noexcept;

}  // namespace ismc::firmware
