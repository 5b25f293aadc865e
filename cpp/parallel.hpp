// Fixed-size chunks of an index range, run on TBB's threads when crustmesh is built with TBB.
// The chunks do not depend on the thread count, so per-chunk results joined in chunk order are
// the same sequentially and in parallel. Interruption is polled on the calling thread between
// batches of chunks.
#pragma once

#include <algorithm>
#include <cstddef>

#include "interrupt.hpp"

#ifdef CRUSTMESH_WITH_TBB
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#endif

namespace crustmesh {

// The threads for_each_chunk can use: TBB's arena size, 1 without TBB.
inline std::size_t worker_threads() {
#ifdef CRUSTMESH_WITH_TBB
  return static_cast<std::size_t>(std::max(1, tbb::this_task_arena::max_concurrency()));
#else
  return 1;
#endif
}

// Calls body(chunk, begin, end) for every chunk [begin, end) of [0, n) of `chunk` indices.
template <class Body>
void for_each_chunk(std::size_t n, std::size_t chunk, const Body& body, bool parallel = true) {
  const std::size_t n_chunks = (n + chunk - 1) / chunk;
  constexpr std::size_t kBatch = 64;  // chunks between two interruption polls
  for (std::size_t first = 0; first < n_chunks; first += kBatch) {
    const std::size_t last = std::min(n_chunks, first + kBatch);
    const auto run = [&](std::size_t k) { body(k, k * chunk, std::min(n, (k + 1) * chunk)); };
#ifdef CRUSTMESH_WITH_TBB
    if (parallel) {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(first, last, 1),
                        [&](const tbb::blocked_range<std::size_t>& r) {
                          for (std::size_t k = r.begin(); k != r.end(); ++k) run(k);
                        });
    } else {
      for (std::size_t k = first; k < last; ++k) run(k);
    }
#else
    (void)parallel;
    for (std::size_t k = first; k < last; ++k) run(k);
#endif
    poll_interrupt();
  }
}

}  // namespace crustmesh
