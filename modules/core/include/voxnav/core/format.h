#pragma once
/// \file format.h
/// \brief Numbers as text for titles, reports and messages (one copy for the library and the app).

#include <cstddef>
#include <string>

namespace voxnav {

/// printf-formats one number: formatted("%.2f", 3.14159) == "3.14". `format` must hold exactly one
/// floating-point conversion; the result is cut at 63 characters.
[[nodiscard]] std::string formatted(const char* format, double value);

/// The decimal digits of n in groups of three: withThousandsSeparators(1234567) == "1,234,567".
[[nodiscard]] std::string withThousandsSeparators(std::size_t n);

}  // namespace voxnav
