// The console reporter the peer benchmarks share: prints Google Benchmark's table as usual and
// keeps, per benchmark, the median (or the single run) with its counters, so that the program
// can print a table of ratios between Tessera and the peer after the runs.
#pragma once

#include <benchmark/benchmark.h>

#include <map>
#include <string>
#include <vector>

namespace tessera::bench {

class MedianReporter : public benchmark::ConsoleReporter {
 public:
  struct Row {
    double real = 0, cpu = 0;  // ms per iteration (adjusted to the benchmark's time unit)
    std::map<std::string, double> counters;
  };

  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      if (r.error_occurred) continue;
      if (r.run_type == Run::RT_Aggregate && r.aggregate_name != "median") continue;
      Row row{r.GetAdjustedRealTime(), r.GetAdjustedCPUTime(), {}};
      for (const auto& [k, c] : r.counters) row.counters[k] = c.value;
      rows_[r.run_name.function_name] = row;
    }
    ConsoleReporter::ReportRuns(runs);
  }

  const Row* find(const std::string& name) const {
    auto it = rows_.find(name);
    return it == rows_.end() ? nullptr : &it->second;
  }

 private:
  std::map<std::string, Row> rows_;
};

}  // namespace tessera::bench
