// Number parsing as scientific writers print numbers.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace hvc {

// Parses a floating-point token, accepting Fortran's forms: a D exponent ("1.5D-03"), and an
// exponent with the letter dropped, as Fortran prints exponents of three digits ("1.5-103").
// The whole token must be a number. NaN and infinities parse (the caller decides on them).
std::optional<double> parse_real(std::string_view token);
// Parses a whole decimal integer token ("+12", "-3").
std::optional<long long> parse_integer(std::string_view token);

// A number as a message shows it: up to 6 significant digits, no trailing zeros ("0.99", "1e+04").
std::string short_number(double v);

// Splits a line at blanks (spaces, tabs); returns the number of tokens stored (at most max).
int split_tokens(std::string_view line, std::string_view* out, int max);

}  // namespace hvc
