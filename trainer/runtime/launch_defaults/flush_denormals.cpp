#include "trainer/runtime/launch_defaults/flush_denormals.h"

#include <cstdlib>
#include <cstring>

#if defined(__SSE__) || defined(__x86_64__)
#include <xmmintrin.h>
#define MG_HAS_MXCSR 1
#endif

namespace mg {

#ifdef MG_HAS_MXCSR
namespace {
constexpr unsigned kFlushToZero = 0x8000;       // results below FLT_MIN become 0
constexpr unsigned kDenormalsAreZero = 0x0040;  // subnormal operands read as 0
}  // namespace
#endif

DenormalsSetting flush_denormals() {
  const char* choice = std::getenv("MG_DENORMALS");
  if (choice && std::strcmp(choice, "keep") == 0) return DenormalsSetting::kept;
  if (choice && *choice && std::strcmp(choice, "flush") != 0) return DenormalsSetting::bad_value;
#ifdef MG_HAS_MXCSR
  _mm_setcsr(_mm_getcsr() | kFlushToZero | kDenormalsAreZero);
  return DenormalsSetting::flushed;
#else
  return DenormalsSetting::kept;
#endif
}

bool denormals_flushed() {
#ifdef MG_HAS_MXCSR
  const unsigned both = kFlushToZero | kDenormalsAreZero;
  return (_mm_getcsr() & both) == both;
#else
  return false;
#endif
}

}  // namespace mg
