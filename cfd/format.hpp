#pragma once
// Numbers in messages.

#include <cstdio>
#include <string>

namespace cfd {

/// A double as "%.6g": std::to_string's fixed "%f" shows -1e-9 as -0.000000 and 2.5e-4 s as
/// 0.000250, which hides what a message is about.
inline std::string format_number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", value);
  return text;
}

}  // namespace cfd
