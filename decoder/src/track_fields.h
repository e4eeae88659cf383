// The field syntax the head-track formats share (spec/track.md): fields separated by commas
// or white space, numbers spelt whole.
#pragma once

#include <cctype>
#include <charconv>
#include <optional>
#include <string_view>
#include <vector>

namespace stereocast::track_internal {

inline std::vector<std::string_view> split_fields(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t i = 0;
  const auto separator = [&](std::size_t k) {
    return line[k] == ',' || std::isspace(static_cast<unsigned char>(line[k]));
  };
  while (i < line.size()) {
    while (i < line.size() && separator(i)) ++i;
    const std::size_t start = i;
    while (i < line.size() && !separator(i)) ++i;
    if (i > start) fields.push_back(line.substr(start, i - start));
  }
  return fields;
}

// The number a whole field spells; `out_of_range` tells "1e999" from words.
inline std::optional<double> parse_number(std::string_view field, bool& out_of_range) {
  double value = 0;
  const auto [end, error] = std::from_chars(field.data(), field.data() + field.size(), value);
  out_of_range = error == std::errc::result_out_of_range;
  if (error != std::errc() || end != field.data() + field.size()) return std::nullopt;
  return value;
}

}  // namespace stereocast::track_internal
