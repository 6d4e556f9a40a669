// Numbers in messages to the user.
#pragma once

#include <charconv>
#include <string>
#include <system_error>

namespace surge {

// Shortest text that reads back as the same number: "100.5", not std::to_string's "100.500000",
// and enough digits to show why 100.0000001 is beyond 100.
inline std::string formatNumber(double value) {
  char buffer[32];
  const auto [end, error] = std::to_chars(buffer, buffer + sizeof buffer, value);
  return error == std::errc() ? std::string(buffer, end) : std::to_string(value);
}

}  // namespace surge
