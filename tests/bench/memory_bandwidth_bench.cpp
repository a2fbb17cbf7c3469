// How fast this machine streams the data of the largest GP tick: the lower triangles of the seven joints'
// Cholesky factors at N = 1000 (7 x 1000^2 / 2 doubles, 28 MB), read once (a triangular solve's pass), and read
// and written once (the factor update's sweep). The bytes per second it reports bound the N = 1000 tick from
// below (docs/performance.md): no arithmetic of ours, only a sum or an in-place scaling over the array.

#include <benchmark/benchmark.h>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace {

constexpr std::size_t kDoubles = 7u * 1000u * 1000u / 2u;

void BM_StreamRead(benchmark::State& state) {
  const std::vector<double> data(kDoubles, 1.0);
  for (auto _ : state) {
    double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;  // four chains, so that the adds do not bound the loop
    for (std::size_t i = 0; i + 4 <= data.size(); i += 4) {
      s0 += data[i];
      s1 += data[i + 1];
      s2 += data[i + 2];
      s3 += data[i + 3];
    }
    benchmark::DoNotOptimize(s0 + s1 + s2 + s3);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(kDoubles * sizeof(double)));
}
BENCHMARK(BM_StreamRead)->Unit(benchmark::kMicrosecond);

void BM_StreamReadWrite(benchmark::State& state) {
  std::vector<double> data(kDoubles, 1.0);
  for (auto _ : state) {
    for (double& v : data) v = v * 0.999999 + 1e-9;
    benchmark::ClobberMemory();
  }
  // Bytes read (each is also written back).
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(kDoubles * sizeof(double)));
}
BENCHMARK(BM_StreamReadWrite)->Unit(benchmark::kMicrosecond);

}  // namespace
