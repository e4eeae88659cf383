// The run-time choice of the fast row kernels' CPU level (stereocast/cpu_level.h).
#include "stereocast/cpu_level.h"

#include <atomic>
#include <cstdlib>

namespace stereocast {
namespace {

CpuLevel detect() {
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
  __builtin_cpu_init();
  if (__builtin_cpu_supports("x86-64-v4")) return CpuLevel::kX86_64_v4;
  if (__builtin_cpu_supports("x86-64-v3")) return CpuLevel::kX86_64_v3;
#endif
  return CpuLevel::kBaseline;
}

// The level in use; STEREOCAST_CPU_LEVEL (baseline, x86-64-v3, x86-64-v4) lowers it for a run,
// as dav1d's --cpumask does, to time or check a lower level on a newer CPU.
std::atomic<int>& level_in_use() {
  static std::atomic<int> level = [] {
    const CpuLevel best = best_cpu_level();
    const char* forced = std::getenv("STEREOCAST_CPU_LEVEL");
    const std::optional<CpuLevel> asked = forced ? parse_cpu_level(forced) : std::nullopt;
    return int(asked && *asked < best ? *asked : best);
  }();
  return level;
}

}  // namespace

bool cpu_has_avx512_vbmi() {
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
  static const bool has = (__builtin_cpu_init(), __builtin_cpu_supports("avx512vbmi"));
  return has;
#else
  return false;
#endif
}

CpuLevel best_cpu_level() {
  static const CpuLevel best = detect();
  return best;
}

CpuLevel cpu_level() { return CpuLevel(level_in_use().load(std::memory_order_relaxed)); }

void force_cpu_level(std::optional<CpuLevel> level) {
  const CpuLevel best = best_cpu_level();
  level_in_use().store(int(level && *level < best ? *level : best), std::memory_order_relaxed);
}

const char* cpu_level_name(CpuLevel level) {
  switch (level) {
    case CpuLevel::kX86_64_v4:
      return "x86-64-v4";
    case CpuLevel::kX86_64_v3:
      return "x86-64-v3";
    case CpuLevel::kBaseline:
      break;
  }
  return "baseline";
}

std::optional<CpuLevel> parse_cpu_level(std::string_view name) {
  for (const CpuLevel level : {CpuLevel::kBaseline, CpuLevel::kX86_64_v3, CpuLevel::kX86_64_v4})
    if (name == cpu_level_name(level)) return level;
  return std::nullopt;
}

}  // namespace stereocast
