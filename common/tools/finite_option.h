// A CLI11 check for the tools' numeric options: a finite number within [low, high]. CLI11's
// own Range and PositiveNumber let "nan" through (every comparison with NaN is false).
#pragma once

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <string>

namespace stereocast::tools {

inline std::string range_text(double low, double high) {
  char text[64];
  std::snprintf(text, sizeof text, "%g..%g", low, high);
  return text;
}

inline CLI::Validator finite_in(double low, double high) {
  return CLI::Validator(
      [low, high](std::string& text) -> std::string {
        double v = 0;
        try {
          std::size_t used = 0;
          v = std::stod(text, &used);
          if (used != text.size()) return "not a number: " + text;
        } catch (const std::exception&) {
          return "not a number: " + text;
        }
        if (!std::isfinite(v) || v < low || v > high)
          return text + " is not a finite number in " + range_text(low, high);
        return {};
      },
      "FINITE in " + range_text(low, high));
}

}  // namespace stereocast::tools
