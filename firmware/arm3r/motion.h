// Motion: the setpoint queue, interpolation at the servo frame rate, limit and slew clamps, and the
// hold / stop / alarm states (docs/protocol.md sections 5.1 and 7). Pure: the caller feeds frames
// and writes the commanded angles to the servos.
#ifndef ARM3R_MOTION_H
#define ARM3R_MOTION_H

#include "config.h"
#include "settings.h"

#define SP_PEN 0x01     // pen down during the segment toward this setpoint
#define SP_STREAM 0x02  // a streamed setpoint (S): arms the host watchdog

struct Setpoint {
  int16_t a[ARM3R_JOINTS];  // 0.01 deg
  uint16_t ms;              // duration of the segment toward it
  uint8_t flags;
};

enum MotionState : uint8_t { MS_IDLE, MS_RUN, MS_HOLD, MS_STOP, MS_ALARM };

class Motion {
 public:
  // Start at pose (0.01 deg), the pen up, nothing queued.
  void init(const int32_t pose[ARM3R_JOINTS]);

  // The queue.
  uint8_t free_slots() const { return (uint8_t)(ARM3R_QUEUE - count_); }
  bool push(const Setpoint &sp);  // false when full
  // The target of the last setpoint queued (or the current target when the queue is empty).
  const int32_t *last_target() const { return last_; }
  bool last_pen() const { return last_pen_; }

  // One servo frame of dt_ms: advance the stream clock, interpolate, clamp.
  void frame(uint16_t dt_ms, const Settings &s);

  // Real-time and fault handling.
  void hold() { hold_ = true; }
  void resume() { hold_ = false; }
  void stop();                 // hold where it is, drop the queue, latch
  // Hold where it is and drop the queue, leave feed hold, latch nothing (Idle after it); false
  // (and nothing done) while a stop or an alarm is latched.
  bool cancel();
  void alarm(uint8_t code);    // the same, latching an alarm code
  void clear();                // unlatch stop and alarm; hold where it is
  // Restart at pose (servos enabled again, soft start): drop the queue, command = pose.
  void restart(const int32_t pose[ARM3R_JOINTS]);

  MotionState state() const;
  bool stopped() const { return stopped_; }
  uint8_t alarm_code() const { return alarm_; }
  bool held() const { return hold_; }
  // Nothing queued, nothing executing, the command at its target.
  bool idle() const;
  // A streamed setpoint is queued or executing (the watchdog is armed).
  bool streaming() const { return stream_count_ > 0; }

  const int32_t *commanded() const { return cmd_; }
  bool pen() const { return pen_; }

 private:
  void pop_into_segment();
  void drop();

  Setpoint q_[ARM3R_QUEUE];
  uint8_t head_, count_;
  uint8_t stream_count_;  // streamed setpoints queued or executing
  // The segment executing: from from_ to to_ over seg_ms_, seg_t_ ms elapsed.
  int32_t from_[ARM3R_JOINTS], to_[ARM3R_JOINTS];
  uint16_t seg_ms_, seg_t_;
  bool seg_active_, seg_stream_;
  int32_t cmd_[ARM3R_JOINTS];
  int32_t last_[ARM3R_JOINTS];
  bool last_pen_, pen_;
  bool hold_, stopped_;
  uint8_t alarm_;
};

// Clamp helpers, exposed for the tests.
int32_t clamp_i32(int32_t v, int32_t lo, int32_t hi);
// Move from cur toward target by at most max_step.
int32_t slew(int32_t cur, int32_t target, int32_t max_step);

#endif
