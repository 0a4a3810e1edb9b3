// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// Counts the calls to malloc, calloc and realloc of the calling thread by interposing them (glibc only; not under the
// sanitizers, which interpose them themselves: OMPL_REPLAN_COUNT_MALLOC is defined where the count works). Include it
// in exactly one source file of a test executable.
#ifndef OMPL_REPLAN_TESTS_MALLOC_COUNTER_
#define OMPL_REPLAN_TESTS_MALLOC_COUNTER_

#include <cstdlib>

#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
#define OMPL_REPLAN_COUNT_MALLOC 1
extern "C"
{
    void *__libc_malloc(std::size_t size);
    void *__libc_calloc(std::size_t count, std::size_t size);
    void *__libc_realloc(void *p, std::size_t size);
    void __libc_free(void *p);
}

namespace
{
thread_local long mallocCount = 0;
}  // namespace

// Every allocation of the process goes through these (operator new and Eigen's aligned_malloc call malloc).
extern "C" void *malloc(std::size_t size) noexcept
{
    ++mallocCount;
    return __libc_malloc(size);
}
extern "C" void *calloc(std::size_t count, std::size_t size) noexcept
{
    ++mallocCount;
    return __libc_calloc(count, size);
}
extern "C" void *realloc(void *p, std::size_t size) noexcept
{
    ++mallocCount;
    return __libc_realloc(p, size);
}
extern "C" void free(void *p) noexcept
{
    __libc_free(p);
}
#endif

#endif
