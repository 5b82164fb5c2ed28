#pragma once
/// @file
/// Text formatting for the reports of `ismc reproduce` (docs/reproduction.md): numbers exactly or rounded,
/// base64 for the figures embedded in HTML, HTML escaping and the small inline Markdown subset the report's
/// texts use. Pure functions of their arguments; host-side.

#include <string>
#include <string_view>

namespace ismc::report {

/// The shortest decimal text that reads back to the same double ("nan", "inf", "-inf" for the others).
std::string exact_number(double v);

/// v with `decimals` digits after the point ("%.*f"); for |v| < 10^-decimals (but not 0) and for huge values
/// it switches to scientific notation with `decimals` digits so that small errors do not print as 0.0000.
std::string rounded_number(double v, int decimals);

/// RFC 4648 base64 (standard alphabet, '=' padding, no line breaks).
std::string base64_encode(std::string_view bytes);

/// Escapes &, <, >, " for HTML text and attributes.
std::string html_escape(std::string_view text);

/// The inline Markdown subset the report uses (`code` and **bold**), as escaped HTML.
std::string inline_markdown_to_html(std::string_view text);

}  // namespace ismc::report
