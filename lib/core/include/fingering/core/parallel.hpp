#pragma once
// The toolkit's one way to run work on threads: OpenMP (docs/architecture.md, "Threads"). The
// generator's kernels use `#pragma omp` directly; everything else goes through parallel_for(),
// which adds what a bare OpenMP loop lacks: an exception thrown by an item reaches the caller
// (an exception may not leave an OpenMP region), and the items not yet started are skipped.
// OpenMP keeps its threads between regions, so a loop per batch costs no thread start.
//
// **Example**:
//   std::vector<Extractor> per_worker(threads, Extractor(options));
//   parallel_for(frames.size(), threads, [&](std::size_t i, unsigned w) {
//     out[i] = per_worker[w](frames[i]);
//   });
#include <cstddef>
#include <functional>

namespace fingering {

/// The threads a "0 = all cores" setting stands for: OpenMP's default team size, which is
/// OMP_NUM_THREADS when set, else the cores this process may run on. At least 1.
unsigned default_threads();

using ParallelTask = std::function<void(std::size_t index, unsigned worker)>;

/// Runs task(i, worker) for every i in [0, n) on min(threads, n) threads (0 is taken as 1),
/// handing out one index at a time (a slow item never stalls a static split). `worker`
/// (0 .. threads-1) indexes per-thread state. One thread runs everything in order on the
/// calling thread. If items throw, the first exception is rethrown here once every thread has
/// stopped; items not yet started are skipped.
void parallel_for(std::size_t n, unsigned threads, const ParallelTask& task);

}  // namespace fingering
