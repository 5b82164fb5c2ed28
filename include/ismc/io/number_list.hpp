#pragma once
/// @file
/// A list of numbers written on the command line ("0.1,-0.2,3e-1", the --q of `ismc dynamics`, the --seed of
/// `ismc ik`, a --window). Host-side; a refusal is InputError(usage) naming the option.

#include <string_view>
#include <vector>

namespace ismc {

/// Parses "v1,v2,...,vn" into finite doubles; spaces around a value are allowed, a leading '+' too. Refuses
/// (InputError(usage), "OPTION: expected ..., found ...") an empty text, an empty or non-numeric item, a value
/// out of the range of a double, a non-finite one, and, when expected_count >= 0, any other count.
std::vector<double> parse_number_list(std::string_view option, std::string_view text, int expected_count);

}  // namespace ismc
