// Throughput of the table reader (include/quadlab/io/table.h) on a large serial capture.
// Run: build/release/bench/io_bench   (results: docs/PERFORMANCE.md, "Table reader")
//
// Setup writes /tmp/quadlab_io_bench_<pid>.tsv once: ~100 MB of 1-DOF firmware log lines
// (SPEC.md: time s, r, PWM_4, PWM_2, gyro rate, angle; tab-separated, no header, CRLF), removed
// at exit. bytes_per_second is the file size over the wall time of one full pass (the file is in
// the page cache after the first pass, so this measures parsing, not the disk).
#include <benchmark/benchmark.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "quadlab/io/table.h"

namespace {

constexpr std::size_t kTargetBytes = 100'000'000;

struct Capture {
  std::string path;
  std::size_t bytes = 0;
  std::size_t lines = 0;

  Capture() {
    path = "/tmp/quadlab_io_bench_" + std::to_string(::getpid()) + ".tsv";
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (f == nullptr) {
      std::perror(path.c_str());
      std::abort();
    }
    char line[128];
    while (bytes < kTargetBytes) {
      const double t = 0.01 * static_cast<double>(lines + 1);
      const int r = (static_cast<long>(t) / 8) % 2 == 1 ? 25 : 0;
      const double angle = r * (1.0 - std::exp(-std::fmod(t, 8.0))) + 0.3 * std::sin(40.0 * t);
      const double rate = 12.0 * std::cos(40.0 * t);
      const int u = static_cast<int>(std::lround(8.0 * (r - angle)));
      const int n = std::snprintf(line, sizeof line, "%.2f\t%d\t%d\t%d\t%.4f\t%.4f\r\n", t, r,
                                  1300 + u, 1300 - u, rate, angle);
      std::fwrite(line, 1, static_cast<std::size_t>(n), f);
      bytes += static_cast<std::size_t>(n);
      ++lines;
    }
    std::fclose(f);
  }
  ~Capture() { std::remove(path.c_str()); }
};

const Capture& capture() {
  static const Capture c;
  return c;
}

double peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

// Streaming, constant memory: sum of the angle column over every row. Registered first, so the
// peak_rss_MB counter shows the process's peak before read_table holds a whole table.
void BM_ForEachRow_Firmware100MB(benchmark::State& state) {
  const Capture& c = capture();
  double sum = 0.0;
  std::size_t rows = 0;
  for (auto _ : state) {
    const auto s = quadlab::io::for_each_row(
        c.path, {}, [&](std::span<const double> v, std::size_t) { sum += v[5]; });
    rows = s.rows;
    benchmark::DoNotOptimize(sum);
  }
  if (rows != c.lines) state.SkipWithError("row count differs from the lines written");
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * c.bytes));
  state.counters["rows"] = static_cast<double>(rows);
  state.counters["file_MB"] = static_cast<double>(c.bytes) / 1e6;
  state.counters["peak_rss_MB"] = peak_rss_mb();
}
BENCHMARK(BM_ForEachRow_Firmware100MB)->Unit(benchmark::kMillisecond)->UseRealTime();

// Same file with skip_bad_lines (the mode used on real captures): must cost nothing extra.
void BM_ForEachRow_Firmware100MB_SkipBadLines(benchmark::State& state) {
  const Capture& c = capture();
  quadlab::io::TableReadOptions opt;
  opt.skip_bad_lines = true;
  double sum = 0.0;
  for (auto _ : state) {
    quadlab::io::for_each_row(c.path, opt,
                              [&](std::span<const double> v, std::size_t) { sum += v[5]; });
    benchmark::DoNotOptimize(sum);
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * c.bytes));
}
BENCHMARK(BM_ForEachRow_Firmware100MB_SkipBadLines)->Unit(benchmark::kMillisecond)->UseRealTime();

// The whole table in memory (Eigen matrix + line numbers).
void BM_ReadTable_Firmware100MB(benchmark::State& state) {
  const Capture& c = capture();
  for (auto _ : state) {
    const quadlab::io::Table t = quadlab::io::read_table(c.path);
    benchmark::DoNotOptimize(t.data.data());
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * c.bytes));
  state.counters["peak_rss_MB"] = peak_rss_mb();
}
BENCHMARK(BM_ReadTable_Firmware100MB)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
