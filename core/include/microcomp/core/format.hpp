// Numbers in error messages: short, locale-free, and the same everywhere.
#pragma once

#include <cstddef>
#include <cstdio>
#include <string>

namespace microcomp {

/// v with 6 significant digits ("0.00021", "1.5e+09"), for messages only.
inline std::string format_number(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", v);
  return buffer;
}

/// Length in bytes of the well-formed UTF-8 sequence starting at text[i]
/// (1 for ASCII, 2..4 otherwise), or 0 if none starts there: a stray
/// continuation byte, an overlong form, a surrogate, a truncated sequence or a
/// code point above U+10FFFF.
inline std::size_t utf8_sequence_at(const std::string& text, std::size_t i) {
  const unsigned char c = static_cast<unsigned char>(text[i]);
  if (c < 0x80) return 1;
  const int n = (c >> 5) == 0x6 ? 1 : (c >> 4) == 0xE ? 2 : (c >> 3) == 0x1E ? 3 : 0;
  if (n == 0 || i + static_cast<std::size_t>(n) >= text.size()) return 0;
  unsigned long cp = c & (0x3Fu >> n);
  for (int k = 1; k <= n; ++k) {
    const unsigned char d = static_cast<unsigned char>(text[i + static_cast<std::size_t>(k)]);
    if ((d >> 6) != 0x2) return 0;
    cp = (cp << 6) | (d & 0x3Fu);
  }
  static const unsigned long smallest[] = {0, 0x80, 0x800, 0x10000};  // no overlong forms
  if (cp < smallest[n] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return 0;
  return static_cast<std::size_t>(n) + 1;
}

/// True if text is well-formed UTF-8 throughout.
inline bool valid_utf8(const std::string& text) {
  for (std::size_t i = 0, n = 0; i < text.size(); i += n)
    if ((n = utf8_sequence_at(text, i)) == 0) return false;
  return true;
}

/// Text as one printable line, for quoting what a user typed in a message: a
/// control character (newline, tab, NUL, ...) or a byte that is not part of
/// well-formed UTF-8 becomes a visible escape ("\\n", "\\x1b", "\\xff"), so a
/// message stays one line whatever the input held.
inline std::string printable_line(const std::string& text) {
  static const char* hex = "0123456789abcdef";
  std::string out;
  out.reserve(text.size());
  std::size_t i = 0;
  while (i < text.size()) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    const std::size_t n = utf8_sequence_at(text, i);
    if (n > 0 && c >= 0x20 && c != 0x7F) {
      out.append(text, i, n);
      i += n;
      continue;
    }
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c == '\r') {
      out += "\\r";
    } else {
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 0xF];
    }
    ++i;
  }
  return out;
}

}  // namespace microcomp
