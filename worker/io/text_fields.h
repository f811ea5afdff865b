#pragma once
// Fields of a line of a text file, shared by the readers of worker/io
// (extended XYZ, series CSV), so that a number and a field mean the same in
// both.

#include <string>
#include <vector>

namespace rheo::io {

// The whole of t as a finite double (strtod: decimal or exponent form);
// false for an empty field, trailing characters, nan or inf.
bool parse_double(const std::string& t, double& v);

// The fields of s between separators, an empty one where two separators
// meet or s ends with one ("a,,b," gives four fields; "" gives none).
std::vector<std::string> split(const std::string& s, char sep);

// s without a trailing carriage return (a file written with CRLF line ends).
std::string without_cr(std::string s);

}  // namespace rheo::io
