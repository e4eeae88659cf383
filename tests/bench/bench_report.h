// The benchmarks' reporters: each keeps every benchmark's median and prints them at the end
// as one Markdown table. bench_warp's (RatioReporter) sets them beside the ratios measured in
// the same run: against the memory floor, against the plain Z-buffer reference warp, and
// against the kernel's plain twin. Ratios are of wall time; the CPU column shows how much of it
// the process really ran on a shared machine.
#pragma once

#include <benchmark/benchmark.h>

#include <cstdio>
#include <string>
#include <utility>
#include <vector>

namespace stereocast::bench {

// A console reporter that keeps each benchmark's median (of its repetitions; a single
// repetition reports no aggregates, and then its one run), for a table printed at the end.
class MedianReporter : public benchmark::ConsoleReporter {
 public:
  struct Median {
    std::string name;
    double wall_ms, cpu_ms;  // CPU: of the calling thread unless the benchmark measures the process
  };

  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& run : runs) {
      const bool median = run.run_type == Run::RT_Aggregate && run.aggregate_name == "median";
      const bool single = run.run_type == Run::RT_Iteration && run.repetitions <= 1;
      if (!run.error_occurred && (median || single))
        medians_.push_back(
            {run.run_name.function_name, run.GetAdjustedRealTime(), run.GetAdjustedCPUTime()});
    }
  }

  const std::vector<Median>& medians() const { return medians_; }

  // Wall-clock milliseconds (the benchmarks report in ms); negative when absent.
  double median_of(const std::string& name) const {
    for (const Median& m : medians_)
      if (m.name == name) return m.wall_ms;
    return -1;
  }

 private:
  std::vector<Median> medians_;
};

class RatioReporter : public MedianReporter {
 public:
  void print_table() const {
    std::printf(
        "\n| benchmark | median wall ms | median CPU ms | x memory floor "
        "| speed-up vs Z-buffer reference | speed-up vs plain twin |\n"
        "|---|---:|---:|---:|---:|---:|\n");
    for (const Median& m : medians()) {
      const std::string& name = m.name;
      const double ms = m.wall_ms;
      const std::string size = name.substr(0, name.find('/'));
      const double floor_ms = median_of(size + "/memory_floor");
      const double zbuffer_ms = median_of(size + "/zbuffer_reference");
      const double plain_ms = name.ends_with("_plain") ? -1 : median_of(name + "_plain");
      std::printf("| %s | %.2f | %.2f | %s | %s | %s |\n", name.c_str(), ms, m.cpu_ms,
                  ratio(ms, floor_ms).c_str(), ratio(zbuffer_ms, ms).c_str(),
                  ratio(plain_ms, ms).c_str());
    }
  }

 private:
  static std::string ratio(double numerator, double denominator) {
    if (numerator <= 0 || denominator <= 0) return "";
    char text[32];
    std::snprintf(text, sizeof text, "%.2f", numerator / denominator);
    return text;
  }
};

}  // namespace stereocast::bench
