// Invariant checks for datri. DATRI_ASSERT is always on: a broken invariant in a simulator that
// trains policies silently corrupts results, so we pay the branch.
#pragma once

#include <cstdio>
#include <cstdlib>

namespace datri {

[[noreturn]] inline void AssertFail(const char* expr, const char* file, int line, const char* msg) {
  std::fprintf(stderr, "datri: invariant violated: %s (%s) at %s:%d\n", expr, msg, file, line);
  std::abort();
}

}  // namespace datri

#define DATRI_ASSERT(expr, msg)                                  \
  do {                                                           \
    if (!(expr)) ::datri::AssertFail(#expr, __FILE__, __LINE__, msg); \
  } while (false)
