// tests/alloc_counter.hpp: replaces the global operator new/delete with malloc-based ones
// that count every allocation, so a test can prove a per-frame call allocates nothing.
// Include in exactly one translation unit of a test executable (each act test is one).
#pragma once

#include <atomic>
#include <cstdlib>
#include <new>

// GCC cannot see that the replaced operator new below is malloc-based and warns about
// mismatched new/delete after inlining; silenced for the including test only.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif

namespace act::test {
inline std::atomic<long> g_allocations{0};
/// Number of operator new calls so far in this process.
inline long allocations() noexcept { return g_allocations.load(); }
}  // namespace act::test

void* operator new(std::size_t n) {
  ++act::test::g_allocations;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
