// How many threads a run may ask for, and how many cores it has.
#pragma once

#include <sched.h>

#include <algorithm>
#include <thread>

namespace hotbed {

// The most threads one run may ask for (--threads). A thread count is a list of per-thread buffers and an
// OpenMP team: 100,000 of them exhaust the stack and the heap (SIGSEGV, "Thread creation failed",
// bad_alloc) long before any machine has as many cores; 1,024 is above every single machine we know of.
constexpr int kMaxThreads = 1024;

// The cores this process may run on (its affinity mask, as taskset and cgroups set it), at least 1.
inline int available_cores() {
    cpu_set_t set;
    if (sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
    return std::max(1u, std::thread::hardware_concurrency());
}

}  // namespace hotbed
