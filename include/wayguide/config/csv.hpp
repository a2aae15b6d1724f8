#pragma once
/// @file
/// CSV cells as wayguide writes them and lines as it splits them (RFC 4180 quoting: a field in
/// double quotes may hold the delimiter, and "" stands for one quote; no line breaks in a field).

#include <string>
#include <vector>

namespace wayguide::config {

/// A number cell: format_number's shortest round-trip text, or empty for NaN and ±inf.
std::string csv_number(double value);

/// `text` in double quotes, each quote doubled and each line break made a space.
std::string csv_quoted(const std::string& text);

/// `text` as it is, or csv_quoted(text) when it holds a comma, a quote or a line break.
std::string csv_field(const std::string& text);

/// True when `text` is one or more decimal digits and nothing else (a row or run index).
bool is_digits(const std::string& text);

/// Splits one line into its fields at `delimiter`, outside quotes, removing the quoting. A line
/// of n delimiters has n + 1 fields (an empty line has one, empty).
std::vector<std::string> split_csv_line(const std::string& line, char delimiter = ',');

}  // namespace wayguide::config
