#pragma once

// Memory estimates before large allocations (docs/layers.md, "Threads"). A constructor that
// sizes storage by N, nv or dimU first estimates the bytes and refuses, with the figure, what
// this process cannot get: running out part-way ends in an allocation failure somewhere
// inside Eigen or, once overcommitted pages are touched, in the kernel's OOM killer.

#include <sys/resource.h>
#include <unistd.h>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <string>

#include "idmpc/error.hpp"

namespace idmpc {

/// What this process can still allocate, in bytes, and what bounds it.
struct MemoryLimit {
  double bytes = 0.0;
  const char* source = "";
};

namespace detail {

// The figure after `key` in /proc/meminfo, in bytes (the file gives kB), or -1.
inline double meminfoBytes(const char* key) {
  std::FILE* f = std::fopen("/proc/meminfo", "r");
  if (f == nullptr) return -1.0;
  double bytes = -1.0;
  char line[256];
  const size_t n = std::strlen(key);
  while (std::fgets(line, sizeof line, f) != nullptr) {
    double kb = 0.0;
    if (std::strncmp(line, key, n) == 0 && std::sscanf(line + n, " %lf", &kb) == 1) {
      bytes = kb * 1024.0;
      break;
    }
  }
  std::fclose(f);
  return bytes;
}

// The free bytes inside this process's heap (glibc's mallinfo2), which a new allocation may
// reuse without asking the system; 0 where the allocator does not tell.
inline double heapFree() {
#if defined(__GLIBC__) && (__GLIBC__ > 2 || (__GLIBC__ == 2 && __GLIBC_MINOR__ >= 33))
  return static_cast<double>(mallinfo2().fordblks);
#else
  return 0.0;
#endif
}

// The number a file starts with (a cgroup's limit or usage), or -1 ("max", no file).
inline double fileNumber(const char* path) {
  std::FILE* f = std::fopen(path, "r");
  if (f == nullptr) return -1.0;
  double x = -1.0;
  if (std::fscanf(f, "%lf", &x) != 1) x = -1.0;
  std::fclose(f);
  return x;
}

}  // namespace detail

/// The smallest of: the memory the machine has available (MemAvailable in /proc/meminfo, or
/// the physical memory from sysconf(_SC_PHYS_PAGES) without it), what the cgroup's memory
/// limit leaves (v2 or v1, at /sys/fs/cgroup) and what the address-space limit (ulimit -v)
/// leaves beside the process's present size; plus the free space inside the process's heap,
/// which each of them counts as taken.
inline MemoryLimit memoryLimit() {
  MemoryLimit limit;
  const double page = static_cast<double>(sysconf(_SC_PAGESIZE));
  const double available = detail::meminfoBytes("MemAvailable:");
  if (available >= 0.0) {
    limit = {available, "MemAvailable in /proc/meminfo"};
  } else {
    limit = {static_cast<double>(sysconf(_SC_PHYS_PAGES)) * page, "the physical memory"};
  }
  double cgroup_max = detail::fileNumber("/sys/fs/cgroup/memory.max");
  double cgroup_used = detail::fileNumber("/sys/fs/cgroup/memory.current");
  if (cgroup_max < 0.0) {
    cgroup_max = detail::fileNumber("/sys/fs/cgroup/memory/memory.limit_in_bytes");
    cgroup_used = detail::fileNumber("/sys/fs/cgroup/memory/memory.usage_in_bytes");
  }
  // v1 reports "no limit" as a number near 2^63.
  if (cgroup_max > 0.0 && cgroup_max < 1e18 && cgroup_used >= 0.0 &&
      cgroup_max - cgroup_used < limit.bytes) {
    limit = {std::max(0.0, cgroup_max - cgroup_used), "the cgroup's memory limit"};
  }
  rlimit as{};
  if (getrlimit(RLIMIT_AS, &as) == 0 && as.rlim_cur != RLIM_INFINITY) {
    double pages = 0.0;
    if (std::FILE* f = std::fopen("/proc/self/statm", "r")) {
      if (std::fscanf(f, "%lf", &pages) != 1) pages = 0.0;
      std::fclose(f);
    }
    const double left = static_cast<double>(as.rlim_cur) - pages * page;
    if (left < limit.bytes) limit = {std::max(0.0, left), "the address-space limit, ulimit -v"};
  }
  limit.bytes += detail::heapFree();
  return limit;
}

/// A size for messages: "512 kB", "1.34 GB" (decimal units, three figures).
inline std::string formatBytes(double bytes) {
  const char* units[] = {"B", "kB", "MB", "GB", "TB", "PB"};
  int u = 0;
  while (bytes >= 1000.0 && u < 5) {
    bytes /= 1000.0;
    ++u;
  }
  char text[32];
  std::snprintf(text, sizeof text, "%.3g %s", bytes, units[u]);
  return text;
}

/// Estimates below this are not checked: reading the limits costs more than they risk.
constexpr double kMemoryCheckFloor = 64e6;

/// Throws idmpc::Error "<who>: <what> would need about <bytes>, more than the <limit> this
/// process can still get (<what bounds it>)<advice>" when `bytes` exceed memoryLimit().
inline void checkMemory(const std::string& who,
                        const std::string& what,
                        double bytes,
                        const std::string& advice = "") {
  if (!(bytes >= kMemoryCheckFloor)) return;
  const MemoryLimit limit = memoryLimit();
  if (bytes <= limit.bytes) return;
  fail(who,
       ": ",
       what,
       " would need about ",
       formatBytes(bytes),
       ", more than the ",
       formatBytes(limit.bytes),
       " this process can still get (",
       limit.source,
       ")",
       advice);
}

/// The heap bytes this process has allocated and not freed (glibc's mallinfo2: the arenas and
/// the mmapped chunks), or -1 where the allocator does not tell.
inline double heapInUse() {
#if defined(__GLIBC__) && (__GLIBC__ > 2 || (__GLIBC__ == 2 && __GLIBC_MINOR__ >= 33))
  const struct mallinfo2 m = mallinfo2();
  return static_cast<double>(m.uordblks) + static_cast<double>(m.hblkhd);
#else
  return -1.0;
#endif
}

/// The bytes of what make() returns: its heap allocations (heapInUse before and after, so no
/// other thread should allocate meanwhile) and its own size; -1 where heapInUse cannot tell.
template <class Make>
double bytesOf(Make&& make) {
  const double before = heapInUse();
  if (before < 0.0) return -1.0;
  const auto made = make();
  return std::max(0.0, heapInUse() - before) + static_cast<double>(sizeof(made));
}

/// For a problem of `stages` stages of `stage_bytes` each (bytesOf one; nothing is checked
/// for a negative figure): checkMemory of the whole, named "<stages> stages of <stage_bytes>
/// each" (`what`: what a stage holds).
inline void checkStageMemory(const std::string& who,
                             const std::string& what,
                             int stages,
                             double stage_bytes) {
  if (stage_bytes < 0.0) return;
  checkMemory(who,
              "N = " + std::to_string(stages) + " stages of " + formatBytes(stage_bytes) +
                  " each (" + what + ")",
              stages * stage_bytes,
              "; use fewer stages");
}

}  // namespace idmpc
