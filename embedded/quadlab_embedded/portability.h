// quadlab embedded code: the portability layer.
//
// Everything under embedded/quadlab_embedded/ is header-only C++14 that builds unchanged with
// avr-g++ 5.4 (ATmega328P, avr-libc) and with the host g++ (software-in-the-loop, unit tests).
// It uses float arithmetic only, no heap, no exceptions, no RTTI and no C++ standard library:
// the only header it includes is the freestanding <stdint.h>. The single libm function it needs
// (square root) is reached through a compiler builtin, so that neither <cmath> nor <math.h> is
// included: on the host __builtin_sqrtf becomes the sqrtss instruction, on the AVR a call to
// avr-libc's sqrt() (float == double there). Both are the IEEE correctly rounded square root.
#ifndef QUADLAB_EMBEDDED_PORTABILITY_H
#define QUADLAB_EMBEDDED_PORTABILITY_H

#include <stdint.h>

namespace quadlab {
namespace embedded {

/// Square root of x ≥ 0 in float (IEEE correctly rounded on both targets).
inline float sqrt_f(float x) { return __builtin_sqrtf(x); }

/// |x| without a libm call.
inline float abs_f(float x) { return x < 0.0f ? -x : x; }

/// x clamped to [lo, hi] (lo ≤ hi).
inline float clamp_f(float x, float lo, float hi) { return x < lo ? lo : (x > hi ? hi : x); }

}  // namespace embedded
}  // namespace quadlab

#endif  // QUADLAB_EMBEDDED_PORTABILITY_H
