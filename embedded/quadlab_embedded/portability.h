// quadlab embedded code: the portability layer.
//
// Everything under embedded/quadlab_embedded/ is header-only C++14 that builds unchanged with
// avr-g++ 5.4 (ATmega328P, avr-libc) and with the host g++ (software-in-the-loop, unit tests).
// It uses float and integer arithmetic only, no heap, no exceptions, no RTTI and no C++ standard
// library: the only headers it includes are the freestanding <stdint.h> and, on the AVR,
// avr-libc's <avr/pgmspace.h> (to read constant tables from flash). The single libm function it needs
// (square root) is reached through a compiler builtin, so that neither <cmath> nor <math.h> is
// included: on the host __builtin_sqrtf becomes the sqrtss instruction, on the AVR a call to
// avr-libc's sqrt() (float == double there). Both are the IEEE correctly rounded square root.
#ifndef QUADLAB_EMBEDDED_PORTABILITY_H
#define QUADLAB_EMBEDDED_PORTABILITY_H

#include <stdint.h>

// Constant tables: in flash (PROGMEM, read with LPM) on the AVR, whose RAM is 2 KB; plain
// constants on the host.
#ifdef __AVR__
#include <avr/pgmspace.h>
#define QUADLAB_FLASH PROGMEM
#else
#define QUADLAB_FLASH
#endif

namespace quadlab {
namespace embedded {

/// The byte at `p` of a table declared QUADLAB_FLASH.
inline uint8_t flash_byte(const uint8_t* p) {
#ifdef __AVR__
  return pgm_read_byte(p);
#else
  return *p;
#endif
}

/// Square root of x ≥ 0 in float (IEEE correctly rounded on both targets).
inline float sqrt_f(float x) { return __builtin_sqrtf(x); }

/// |x| without a libm call.
inline float abs_f(float x) { return x < 0.0f ? -x : x; }

/// x clamped to [lo, hi] (lo ≤ hi).
inline float clamp_f(float x, float lo, float hi) { return x < lo ? lo : (x > hi ? hi : x); }

}  // namespace embedded
}  // namespace quadlab

#endif  // QUADLAB_EMBEDDED_PORTABILITY_H
