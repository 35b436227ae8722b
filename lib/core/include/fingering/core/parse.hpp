#pragma once
// Strict number parsing for flags and text files (std::from_chars: no locale, no iostream).
// Every failure throws InputError naming `what` (a flag or file:line) and the offending text.
#include <string>
#include <string_view>
#include <vector>

namespace fingering {

/// Parses the whole of `text` as a finite double; throws InputError("<what>: expected a number,
/// got '<text>'") otherwise. NaN and inf are rejected.
double parse_double(std::string_view text, std::string_view what);

/// Parses "a,b,c" into finite doubles.
std::vector<double> parse_double_list(std::string_view text, std::string_view what);

/// Parses "MIN:MAX:COUNT" into COUNT evenly spaced values (COUNT >= 1, MIN <= MAX).
std::vector<double> parse_range(std::string_view text, std::string_view what);

/// A number as messages show it: printf's %g (6 significant digits, "0.5", "1e-05", "nan"), not
/// std::to_string's fixed "0.500000".
std::string number_text(double v);

/// `text` with its control characters written as escapes (\n, \r, \t, \xHH), so that a message
/// that quotes user text - a key, a value, a file name - stays one line (issue 23 #11).
std::string one_line(std::string_view text);

/// Parses "a,b,c,d" into exactly `count` integers.
std::vector<long> parse_int_list(std::string_view text, std::size_t count, std::string_view what);

}  // namespace fingering
