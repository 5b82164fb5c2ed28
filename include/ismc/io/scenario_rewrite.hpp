#pragma once
/// @file
/// A scenario file re-written with overrides: the file's YAML tree with each "key=value" (the --set form of
/// io/scenario.hpp) put in place of the node at its dotted key (mappings created on the way), emitted again as
/// YAML. The scalars keep their text, so every number reads back to the same double and the re-written file,
/// loaded without overrides, is the scenario the original with those overrides was (comments are not kept).
/// Used by `ismc tune` to write the tuned scenario (docs/tune.md). Host-side.

#include <string>
#include <vector>

namespace ismc {

/// The YAML text of the scenario file at `path` with `overrides` applied, to be stored in folder `target_dir`:
/// a plant.model that names a model file by a relative path is re-written relative to target_dir, so that the
/// new file finds the same model. `comment` (may be empty; one or more lines) is written at the top as YAML
/// comments. Throws InputError(bad_file) if the file does not parse, InputError(usage) for an override without
/// '=' or with a key that crosses a value that is not a mapping.
std::string rewrite_scenario_yaml(const std::string& path, const std::vector<std::string>& overrides,
                                  const std::string& target_dir, const std::string& comment = {});

}  // namespace ismc
