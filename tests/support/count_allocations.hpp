// Counts one thread's calls of the global operator new, for the tests that prove a path
// allocates nothing. It replaces operator new for the whole program: include it in exactly one
// source file of a test program, and give such a test its own program.
//   pb::test::allocations::start();  ...the path...  EXPECT_EQ(pb::test::allocations::stop(), 0);
// Only the calling thread counts, so a helper thread (a fake peer, a sender) may allocate freely.
#pragma once

#include <cstdlib>
#include <new>

namespace pb::test::allocations {
inline thread_local bool counting = false;
inline thread_local long counted = 0;
inline void start() {
  counted = 0;
  counting = true;
}
inline long stop() {
  counting = false;
  return counted;
}
}  // namespace pb::test::allocations

// g++ 12 cannot see that this new and these deletes are a pair (both malloc/free) once they
// are inlined into gtest's code, and warns -Wmismatched-new-delete; the pairing is right.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t n) {
  if (pb::test::allocations::counting) ++pb::test::allocations::counted;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
// The nothrow forms too (std::stable_sort's temporary buffer uses them): every form that can
// reach the free() below must come from the malloc() above, or a sanitizer sees a mismatch.
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  if (pb::test::allocations::counting) ++pb::test::allocations::counted;
  return std::malloc(n ? n : 1);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
#pragma GCC diagnostic pop
