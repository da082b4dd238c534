// Small text helpers shared by the configuration and data-file readers.
#pragma once

#include <string>

namespace vtd {

/// `text` without the leading and trailing characters of `blanks`.
inline std::string trim(const std::string& text, const char* blanks = " \t\r") {
  const auto first = text.find_first_not_of(blanks);
  if (first == std::string::npos) return "";
  return text.substr(first, text.find_last_not_of(blanks) - first + 1);
}

}  // namespace vtd
