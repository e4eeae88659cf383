// The CPU levels a kernel test runs at (stereocast/cpu_level.h): every level this machine can
// run, so that a level the CI machine would not pick is tested too, and their names as test
// suffixes.
#pragma once

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "stereocast/cpu_level.h"

namespace stereocast::test {

// From `lowest` up to the best this CPU runs.
inline std::vector<CpuLevel> levels_of_this_cpu(CpuLevel lowest = CpuLevel::kBaseline) {
  std::vector<CpuLevel> levels;
  for (int l = int(lowest); l <= int(best_cpu_level()); ++l) levels.push_back(CpuLevel(l));
  return levels;
}

// "baseline", "x86_64_v3", "x86_64_v4": INSTANTIATE_TEST_SUITE_P's name generator.
inline std::string level_test_name(const ::testing::TestParamInfo<CpuLevel>& level) {
  std::string name = cpu_level_name(level.param);
  for (char& c : name)
    if (c == '-') c = '_';
  return name;
}

}  // namespace stereocast::test
