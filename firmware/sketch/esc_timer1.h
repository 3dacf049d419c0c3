// quadlab rig firmware: the time base and the ESC pulse output on Timer1 (ATmega328P, 16 MHz).
//
// Debian ships no Servo library, and the hardware PWM mode 14 of Timer1 is mis-simulated by
// simavr 1.6 (its upstream issue #579), so this uses Timer1 in CTC mode 4 (TOP = OCR1A) with two
// compare interrupts:
//   * prescaler 8 → one tick = 0.5 µs; TOP = kSampleTicks − 1, so COMPA fires once per control
//     period Ts: the control tick;
//   * every kFrameTicks-th tick starts an ESC frame (50 Hz for Ts = 10 ms): COMPB is armed at
//     kPulseOffsetTicks into the period and then walks the edges of two sequential pulses,
//     D3 (motor 4) high for pulse[0] ticks, then D5 (motor 2) high for pulse[1] ticks.
// The pulses start late in the period (after the sensor read, the control step and the serial
// log of the main loop are done) so that no other interrupt delays an edge; Timer0's overflow
// interrupt (Arduino's millis()) is switched off for the same reason. Edge latency is then the
// same for every edge and the pulse widths are exact to a cycle.
#ifndef QUADLAB_ESC_TIMER1_H
#define QUADLAB_ESC_TIMER1_H

#include <avr/interrupt.h>
#include <avr/io.h>
#include <util/atomic.h>

#include "quadlab_gains.h"

namespace esc {

volatile uint8_t g_ticks = 0;         // control ticks since start (wraps)
volatile uint16_t g_pulse[2] = {0, 0};  // next frame's widths [ticks]: motor 4, motor 2
volatile uint8_t g_phase = 0;
volatile uint8_t g_next_portd = 0;  // PORTD value the next COMPB edge writes
uint16_t g_frame_pulse[2] = {0, 0};   // widths latched at the first edge of the frame
uint8_t g_frame_count = 0;

/// Sets the widths [timer ticks] the next frame outputs.
inline void set_pulses(uint16_t motor4, uint16_t motor2) {
  ATOMIC_BLOCK(ATOMIC_RESTORESTATE) {
    g_pulse[0] = motor4;
    g_pulse[1] = motor2;
  }
}

/// Ticks seen so far (read atomically).
inline uint8_t ticks() { return g_ticks; }

/// D3, D5 as outputs (low); Timer1 CTC mode 4, prescaler 8, COMPA interrupt on; Timer0's
/// overflow interrupt off.
inline void begin(uint16_t initial_pulse) {
  DDRD |= _BV(DDD3) | _BV(DDD5);
  PORTD &= static_cast<uint8_t>(~(_BV(PORTD3) | _BV(PORTD5)));
  g_pulse[0] = g_pulse[1] = initial_pulse;
  ATOMIC_BLOCK(ATOMIC_RESTORESTATE) {
    TIMSK0 = 0;  // no millis(): nothing but Timer1 may interrupt near an edge
    TCCR1A = 0;
    TCCR1B = 0;
    TCNT1 = 0;
    OCR1A = quadlab_gen::kSampleTicks - 1;
    OCR1B = quadlab_gen::kPulseOffsetTicks;
    TIFR1 = _BV(OCF1A) | _BV(OCF1B);
    TIMSK1 = _BV(OCIE1A);
    g_frame_count = quadlab_gen::kFrameTicks - 1;  // the first tick starts a frame
    TCCR1B = _BV(WGM12) | _BV(CS11);  // CTC (mode 4, TOP = OCR1A), clk/8
  }
}

}  // namespace esc

ISR(TIMER1_COMPA_vect) {
  ++esc::g_ticks;
  if (++esc::g_frame_count >= quadlab_gen::kFrameTicks) {
    esc::g_frame_count = 0;
    esc::g_phase = 0;
    // the first edge of the frame: D3 up (D5 stays down)
    esc::g_next_portd = static_cast<uint8_t>((PORTD | _BV(PORTD3)) & ~_BV(PORTD5));
    OCR1B = quadlab_gen::kPulseOffsetTicks;
    TIFR1 = _BV(OCF1B);
    TIMSK1 |= _BV(OCIE1B);
  }
}

ISR(TIMER1_COMPB_vect) {
  // The pin state of this edge was computed by the previous interrupt, so the port write is the
  // first thing every edge does: all edges have the same latency and the widths are exact.
  PORTD = esc::g_next_portd;
  const uint8_t phase = esc::g_phase;
  if (phase == 0) {  // D3 went up: latch this frame's widths; next, D3 down and D5 up
    esc::g_frame_pulse[0] = esc::g_pulse[0];
    esc::g_frame_pulse[1] = esc::g_pulse[1];
    OCR1B = quadlab_gen::kPulseOffsetTicks + esc::g_frame_pulse[0];
    esc::g_next_portd = static_cast<uint8_t>((PORTD & ~_BV(PORTD3)) | _BV(PORTD5));
    esc::g_phase = 1;
  } else if (phase == 1) {  // D5 went up: next, D5 down
    OCR1B = quadlab_gen::kPulseOffsetTicks + esc::g_frame_pulse[0] + esc::g_frame_pulse[1];
    esc::g_next_portd = static_cast<uint8_t>(PORTD & ~(_BV(PORTD3) | _BV(PORTD5)));
    esc::g_phase = 2;
  } else {  // both down: the frame is over
    TIMSK1 &= static_cast<uint8_t>(~_BV(OCIE1B));
  }
}

#endif  // QUADLAB_ESC_TIMER1_H
