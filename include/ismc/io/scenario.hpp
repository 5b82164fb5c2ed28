#pragma once
/// @file
/// Scenario files (YAML; format in docs/scenario-format.md) read into a Scenario (run/scenario.hpp).
///
/// Loading validates everything before anything runs, including the reference trajectory itself: the joint
/// reference table is built while the file is read, so a path that is unreachable or leaves the workspace
/// (joint limits, differential-IK tracking bound) is refused like a wrong number, with
///     FILE:LINE: FIELD: expected WHAT, found WHAT-CAME
/// as InputError(ErrorKind::bad_file). Overrides "key=value" (the --set option of `ismc simulate`) replace a
/// value of the file before validation; an error in one names the option instead of the file.

#include <string>
#include <vector>

#include "ismc/run/run.hpp"
#include "ismc/run/scenario.hpp"

namespace ismc {

/// Reads, validates and prepares a scenario file. overrides are "key=value" texts (dotted key, YAML value).
/// Throws InputError(bad_file) on the first problem; InputError(usage) for an override without '='.
Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides = {});

/// The same from text; source names it in messages, base_dir is where relative model files are looked for.
Scenario parse_scenario(const std::string& text, const std::string& source, const std::string& base_dir,
                        const std::vector<std::string>& overrides = {});

}  // namespace ismc
