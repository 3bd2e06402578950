#pragma once
// Text-line helpers for io's readers: trimming, lines of a mapped file, and whitespace-separated
// numbers on one line (the ASCII scan readers: 3DTK, PTX, PCD, PLY).
// Internal to the io module.

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <string>
#include <system_error>
#include <vector>

namespace voxnav::io::detail {

/// `s` without leading and trailing blanks (space, tab, carriage return).
inline std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

/// Cuts a mapped file into lines ('\n', a trailing '\r' dropped), counting them from 1.
struct LineCursor {
  const char* pos;
  const char* end;
  int line = 0;
  /// The next line in [b, e); false at the end of the data.
  bool next(const char*& b, const char*& e) {
    if (pos >= end) return false;
    b = pos;
    const void* nl = std::memchr(pos, '\n', static_cast<std::size_t>(end - pos));
    e = nl ? static_cast<const char*>(nl) : end;
    pos = nl ? e + 1 : end;
    ++line;
    if (e > b && e[-1] == '\r') --e;
    return true;
  }
};

inline bool isBlank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v' || c == ','; }

/// Parses the numbers of [begin, end) (blank- or comma-separated; `#` starts a comment) into
/// `out`. Returns false, with the offending token (up to 40 characters) in `bad`, when a token is
/// not a finite number. Locale-independent (std::from_chars).
inline bool parseNumbers(const char* begin, const char* end, std::vector<double>& out, std::string& bad) {
  out.clear();
  const char* p = begin;
  while (p < end) {
    while (p < end && isBlank(*p)) ++p;
    if (p >= end || *p == '#') break;
    const char* tokenEnd = p;
    while (tokenEnd < end && !isBlank(*tokenEnd) && *tokenEnd != '#') ++tokenEnd;
    const char* q = p;
    if (*q == '+') ++q;  // from_chars does not take a leading '+'
    double v = 0.0;
    const auto [ptr, ec] = std::from_chars(q, tokenEnd, v);
    if (ec != std::errc() || ptr != tokenEnd || !std::isfinite(v)) {
      bad.assign(p, static_cast<std::size_t>(std::min<std::ptrdiff_t>(tokenEnd - p, 40)));
      return false;
    }
    out.push_back(v);
    p = tokenEnd;
  }
  return true;
}

inline bool parseNumbers(const std::string& line, std::vector<double>& out, std::string& bad) {
  return parseNumbers(line.data(), line.data() + line.size(), out, bad);
}

}  // namespace voxnav::io::detail
