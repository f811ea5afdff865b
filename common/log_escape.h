#pragma once
// What a peer sent, made safe for one log line: every byte outside printable
// ASCII (0x20..0x7e) and the backslash become \xNN / \\, so a newline cannot
// forge a log line and an ANSI escape cannot reach a terminal. Long text is
// cut at max_chars (counted after escaping) and marked with "...".
// docs/protocol.md, "Log lines".

#include <cstddef>
#include <string>
#include <string_view>

namespace rheo {

inline std::string log_escape(std::string_view text, std::size_t max_chars = 512) {
  static const char* hex = "0123456789abcdef";
  std::string out;
  out.reserve(text.size() < max_chars ? text.size() : max_chars);
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '\\') {
      out += "\\\\";
    } else if (c >= 0x20 && c <= 0x7e) {
      out += ch;
    } else {
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    }
    if (out.size() >= max_chars) {
      out += "...";
      break;
    }
  }
  return out;
}

}  // namespace rheo
