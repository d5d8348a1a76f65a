#pragma once
// Runs fn(i) for i in [0, n) on `threads` std::threads (0 = hardware concurrency). Work
// is handed out by an atomic counter; callers write results into slot i, so the output
// order never depends on scheduling. If some fn(i) throws, no new indices are started
// and, after all threads have stopped, the exception of the lowest failing index is
// rethrown (deterministic error reporting).
#include <cstdint>
#include <functional>

namespace mg {

int resolve_threads(int threads);
void parallel_for(int64_t n, int threads, const std::function<void(int64_t)>& fn);

}  // namespace mg
