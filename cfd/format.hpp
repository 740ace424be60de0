#pragma once
// Numbers in messages.

#include <cstdarg>
#include <cstddef>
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

/// printf-style text of whatever length it takes: for messages that give several numbers each in
/// a format of its own (a fixed buffer would cut a long one short).
[[gnu::format(printf, 1, 2)]] inline std::string format_text(const char* format, ...) {
  std::va_list args;
  va_start(args, format);
  std::va_list count_args;
  va_copy(count_args, args);
  const int length = std::vsnprintf(nullptr, 0, format, count_args);
  va_end(count_args);
  std::string text(static_cast<std::size_t>(length > 0 ? length : 0), '\0');
  // Writes the terminating '\0' into text[length], which std::string keeps for it.
  if (length > 0) std::vsnprintf(text.data(), text.size() + 1, format, args);
  va_end(args);
  return text;
}

}  // namespace cfd
