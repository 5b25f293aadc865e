// Fixed-size chunks of an index range, run on TBB's threads when crustmesh is built with TBB.
// The chunks do not depend on the thread count, so per-chunk results joined in chunk order are
// the same sequentially and in parallel. Interruption is polled on the calling thread between
// batches of chunks.
#pragma once

#include <algorithm>
#include <cstddef>
#include <stdexcept>
#include <thread>

#include "interrupt.hpp"

#ifdef CRUSTMESH_WITH_TBB
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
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

// Calls body(slot, begin, end) for every chunk [begin, end) of [0, n) of `chunk` indices, the
// chunks claimed one at a time by at most `slots` threads (TBB's, when built with it); `slot`, in
// [0, slots), names the thread that runs the chunk, for per-thread partial results that the
// caller merges (so only for results that do not depend on which thread did which chunk). The
// calling thread polls for interruption after each chunk it runs.
template <class Body>
void for_each_chunk_in_slots(std::size_t n, std::size_t chunk, std::size_t slots,
                             const Body& body) {
  const std::size_t n_chunks = (n + chunk - 1) / chunk;
#ifdef CRUSTMESH_WITH_TBB
  if (slots > 1) {
    const auto caller = std::this_thread::get_id();
    tbb::task_arena arena(static_cast<int>(slots));
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n_chunks, 1),
                        [&](const tbb::blocked_range<std::size_t>& r) {
                          const int slot = tbb::this_task_arena::current_thread_index();
                          if (slot < 0 || static_cast<std::size_t>(slot) >= slots) {
                            throw std::logic_error("a TBB thread outside the arena's slots");
                          }
                          for (std::size_t k = r.begin(); k != r.end(); ++k) {
                            body(static_cast<std::size_t>(slot), k * chunk,
                                 std::min(n, (k + 1) * chunk));
                            if (std::this_thread::get_id() == caller) poll_interrupt();
                          }
                        },
                        // One chunk a task: the other threads stop within a chunk of a signal.
                        tbb::simple_partitioner());
    });
    return;
  }
#endif
  for (std::size_t k = 0; k < n_chunks; ++k) {
    body(std::size_t{0}, k * chunk, std::min(n, (k + 1) * chunk));
    poll_interrupt();
  }
}

}  // namespace crustmesh
