// Duet solver - independent tasks on a few threads, this one among them (the polish's windows of
// one colour, the separation pass's runs). SPDX-License-Identifier: GPL-3.0-or-later
//
// forEachTask(count, threads, task) runs task(i, stop) for every i in [0, count) on up to
// `threads` threads. A task answers false when it was cancelled: no task starts after that, and
// `stop` tells the ones in flight (their own cancel functions read it). The first exception a task
// throws stops the others the same way and is rethrown here once every thread has joined.
// Returns false when a task stopped the rest.
#pragma once

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace duet {

template <class Task>
bool forEachTask(int count, int threads, Task&& task) {
  std::atomic<int> next{0};
  std::atomic<bool> stop{false};
  std::mutex mutex;
  std::exception_ptr failure;
  auto worker = [&]() {
    for (int i; !stop && (i = next.fetch_add(1)) < count;) {
      try {
        if (!task(i, stop)) stop = true;
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!failure) failure = std::current_exception();
        stop = true;
      }
    }
  };
  std::vector<std::thread> pool;
  for (int k = 1; k < std::max(1, std::min(threads, count)); k++) pool.emplace_back(worker);
  worker();
  for (auto& th : pool) th.join();
  if (failure) std::rethrow_exception(failure);
  return !stop;
}

}  // namespace duet
