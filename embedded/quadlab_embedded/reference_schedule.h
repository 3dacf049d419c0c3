// quadlab embedded code: the piecewise-constant reference schedule of the rig experiment.
//
// A schedule is a list of segments (end time [s], value [°]); segment i holds for
//   end_{i−1} < t ≤ end_i          (end_{−1} = −∞; the thesis's `if (a < t & t <= b) r = v`)
// and the last value holds after the last end. The thesis's schedule (SPEC.md): 0° until 7 s, 25°
// to 15 s, 0° to 25 s, 25° to 30 s, 0° to 40 s, 25° to 45 s, 0° to 55 s, 25° to 60 s.
// Time runs in whole control steps t = k·Ts, and the segment ends are rounded to steps once in
// reset(), so that the per-step work is one integer comparison.
#ifndef QUADLAB_EMBEDDED_REFERENCE_SCHEDULE_H
#define QUADLAB_EMBEDDED_REFERENCE_SCHEDULE_H

#include "portability.h"

namespace quadlab {
namespace embedded {

const uint8_t kMaxScheduleSegments = 12;

struct ScheduleSegment {
  float end_s;      ///< the segment holds up to and including this time [s]
  float value_deg;  ///< reference angle [°]
};

struct Schedule {
  uint8_t count;  ///< 1 … kMaxScheduleSegments
  ScheduleSegment segments[kMaxScheduleSegments];
};

/// Steps k with k·Ts ≤ end_s, i.e. round(end_s/Ts) (end_s ≥ 0).
inline uint32_t schedule_end_step(float end_s, float sample_time_s) {
  return static_cast<uint32_t>(end_s / sample_time_s + 0.5f);
}

/// Walks a schedule forward one control step at a time.
class ScheduleCursor {
 public:
  void reset(const Schedule* schedule, float sample_time_s) {
    schedule_ = schedule;
    index_ = 0;
    for (uint8_t i = 0; i < schedule->count; ++i) {
      end_steps_[i] = schedule_end_step(schedule->segments[i].end_s, sample_time_s);
    }
  }
  /// Index of the current segment.
  uint8_t index() const { return index_; }
  /// The reference [°] at step k; k must not decrease between calls. Sets *changed when the
  /// value may differ from the previous call's (a new segment was entered).
  float at_step(uint32_t k, bool* changed) {
    *changed = false;
    while (k > end_steps_[index_] && index_ + 1 < schedule_->count) {
      ++index_;
      *changed = true;
    }
    return schedule_->segments[index_].value_deg;
  }

 private:
  const Schedule* schedule_ = 0;
  uint8_t index_ = 0;
  uint32_t end_steps_[kMaxScheduleSegments] = {};
};

/// The reference [°] at time t [s] (for plotting and host checks; the firmware uses the cursor).
inline float schedule_value_at(const Schedule& s, float t_s) {
  for (uint8_t i = 0; i < s.count; ++i) {
    if (t_s <= s.segments[i].end_s) return s.segments[i].value_deg;
  }
  return s.segments[s.count - 1].value_deg;
}

}  // namespace embedded
}  // namespace quadlab

#endif  // QUADLAB_EMBEDDED_REFERENCE_SCHEDULE_H
