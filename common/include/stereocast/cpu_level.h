// The CPU level of the library's fast row kernels: which instructions the loops that the
// decoder, the receiver and the video planes run per row are compiled for. Chosen once at run
// time from the CPU's features; STEREOCAST_CPU_LEVEL (baseline, x86-64-v3, x86-64-v4) lowers
// it for a run, as dav1d's --cpumask does, to time or check a lower level on a newer CPU.
// Every level gives the same results (the kernels' tests check it on every level the machine
// can run); only speed differs.
#pragma once

#include <optional>
#include <string_view>

namespace stereocast {

// x86-64 (SSE2), x86-64-v3 (AVX2 and FMA), x86-64-v4 (AVX-512). On other CPUs and compilers
// only the baseline exists.
enum class CpuLevel : int { kBaseline = 0, kX86_64_v3 = 1, kX86_64_v4 = 2 };

// What this CPU runs.
CpuLevel best_cpu_level();
// The level in use: best_cpu_level(), or the one forced (never above the best).
CpuLevel cpu_level();
// Forces a level for what follows (nothing: back to the best). Read by every kernel call,
// so tests switch levels between calls; not meant to change while kernels run on other
// threads.
void force_cpu_level(std::optional<CpuLevel> level);
const char* cpu_level_name(CpuLevel level);
// "baseline", "x86-64-v3" or "x86-64-v4"; anything else is nothing.
std::optional<CpuLevel> parse_cpu_level(std::string_view name);
// Whether the CPU has AVX-512 VBMI (byte permutes across two registers), which some
// x86-64-v4 kernels use beyond the level's own instructions (they test it once, when their
// table is filled).
bool cpu_has_avx512_vbmi();

namespace detail {

// The copies of one loop, Body (a function written once and always inlined), per level, with
// the signature of a kernel table's entry, as dav1d fills its DSP tables: fill() sets the
// entry to the baseline copy, then to each higher level's copy the CPU level allows.
template <auto Body, typename Entry>
struct LevelCopies;
template <auto Body, typename R, typename... P>
struct LevelCopies<Body, R (*)(P...)> {
  static R baseline(P... p) { return Body(p...); }
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
  [[gnu::target("arch=x86-64-v3")]] static R x86_64_v3(P... p) { return Body(p...); }
  [[gnu::target("arch=x86-64-v4")]] static R x86_64_v4(P... p) { return Body(p...); }
#endif
  static void fill(R (*&entry)(P...), CpuLevel level) {
    entry = baseline;
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
    if (level >= CpuLevel::kX86_64_v3) entry = x86_64_v3;
    if (level >= CpuLevel::kX86_64_v4) entry = x86_64_v4;
#else
    (void)level;
#endif
  }
};

// The table for cpu_level() among those Make(level) builds, one per level, once.
template <typename Table, Table (*Make)(CpuLevel)>
const Table& table_at_level() {
  static const Table tables[] = {Make(CpuLevel::kBaseline), Make(CpuLevel::kX86_64_v3),
                                 Make(CpuLevel::kX86_64_v4)};
  return tables[static_cast<int>(cpu_level())];
}

}  // namespace detail

// Fills table entry NAME from the loop NAME_body.
#define STEREOCAST_FILL_ROW_KERNEL(table, name, level) \
  ::stereocast::detail::LevelCopies<&name##_body, decltype(table.name)>::fill(table.name, level)

// The body of a row kernel: one definition, inlined into each level's copy.
#define STEREOCAST_ROW_BODY [[gnu::always_inline]] inline
// Before a row kernel's loop. Inlined into its level copies, the body's __restrict pointers
// no longer tell GCC that its arrays do not overlap, and with many outputs it then gives up
// vectorising; this states it again: no iteration depends on another's stores.
#if defined(__GNUC__) && !defined(__clang__)
#define STEREOCAST_ROW_LOOP_IVDEP _Pragma("GCC ivdep")
#else
#define STEREOCAST_ROW_LOOP_IVDEP
#endif

}  // namespace stereocast
