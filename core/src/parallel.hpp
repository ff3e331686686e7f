// A fork-join loop over [0, n) on a few threads, for the batch entry points.
#ifndef PNPKIT_PARALLEL_HPP
#define PNPKIT_PARALLEL_HPP

#include <algorithm>
#include <cstddef>
#include <system_error>
#include <thread>
#include <vector>

namespace pnpkit::detail {

// The threads a batch runs on: 0 asks for the hardware's concurrency; never more than the work, and
// always 1 on a wasm build without pthreads (std::thread cannot start there).
inline unsigned batch_threads(unsigned requested, std::size_t n) {
#if defined(__EMSCRIPTEN__) && !defined(__EMSCRIPTEN_PTHREADS__)
  (void)requested;
  (void)n;
  return 1;
#else
  unsigned threads = requested == 0 ? std::max(1u, std::thread::hardware_concurrency()) : requested;
  return static_cast<unsigned>(std::max<std::size_t>(1, std::min<std::size_t>(threads, n)));
#endif
}

// Calls chunk(begin, end, k) on contiguous ranges covering [0, n), range k on thread k (range 0 on
// the caller's). A thread that cannot start leaves its range to the caller's thread.
template <class Chunk>
void parallel_chunks(std::size_t n, unsigned threads, Chunk&& chunk) {
  const unsigned count = batch_threads(threads, n);
  const auto bounds = [&](unsigned k) { return n / count * k + std::min<std::size_t>(k, n % count); };
  std::vector<std::thread> workers;
  std::vector<unsigned> orphans;
  for (unsigned k = 1; k < count; ++k) {
    try {
      workers.emplace_back([&, k] { chunk(bounds(k), bounds(k + 1), k); });
    } catch (const std::system_error&) {
      orphans.push_back(k);
    }
  }
  chunk(bounds(0), bounds(1), 0u);
  for (unsigned k : orphans) chunk(bounds(k), bounds(k + 1), k);
  for (std::thread& w : workers) w.join();
}

}  // namespace pnpkit::detail

#endif
