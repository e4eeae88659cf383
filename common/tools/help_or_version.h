// The two arguments every hand-parsed tool answers the same way, whatever else it takes.
#pragma once

#include <iostream>
#include <optional>
#include <string>

namespace stereocast::tools {

// For --help or -h prints `usage`, for --version the line `version`; either way the tool has
// answered and exits with 0, which is returned. Any other argument: nothing.
inline std::optional<int> help_or_version(const std::string& argument, const char* usage,
                                          const std::string& version) {
  if (argument == "--help" || argument == "-h") {
    std::cout << usage;
    return 0;
  }
  if (argument == "--version") {
    std::cout << version << "\n";
    return 0;
  }
  return std::nullopt;
}

}  // namespace stereocast::tools
