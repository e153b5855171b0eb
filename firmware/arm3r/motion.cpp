#include "motion.h"

int32_t clamp_i32(int32_t v, int32_t lo, int32_t hi) { return v < lo ? lo : (v > hi ? hi : v); }

int32_t slew(int32_t cur, int32_t target, int32_t max_step) {
  int32_t d = target - cur;
  if (d > max_step) d = max_step;
  if (d < -max_step) d = -max_step;
  return cur + d;
}

void Motion::init(const int32_t pose[ARM3R_JOINTS]) {
  head_ = count_ = stream_count_ = 0;
  seg_ms_ = seg_t_ = 0;
  seg_active_ = seg_stream_ = false;
  last_pen_ = pen_ = false;
  hold_ = stopped_ = false;
  alarm_ = ALARM_NONE;
  for (uint8_t j = 0; j < ARM3R_JOINTS; j++) cmd_[j] = from_[j] = to_[j] = last_[j] = pose[j];
}

bool Motion::push(const Setpoint &sp) {
  if (count_ >= ARM3R_QUEUE) return false;
  uint8_t tail = (uint8_t)((head_ + count_) % ARM3R_QUEUE);
  q_[tail] = sp;
  count_++;
  if (sp.flags & SP_STREAM) stream_count_++;
  for (uint8_t j = 0; j < ARM3R_JOINTS; j++) last_[j] = sp.a[j];
  last_pen_ = (sp.flags & SP_PEN) != 0;
  return true;
}

void Motion::pop_into_segment() {
  const Setpoint &sp = q_[head_];
  head_ = (uint8_t)((head_ + 1) % ARM3R_QUEUE);
  count_--;
  for (uint8_t j = 0; j < ARM3R_JOINTS; j++) {
    from_[j] = to_[j];
    to_[j] = sp.a[j];
  }
  seg_ms_ = sp.ms ? sp.ms : 1;
  seg_t_ = 0;
  seg_active_ = true;
  seg_stream_ = (sp.flags & SP_STREAM) != 0;
  pen_ = (sp.flags & SP_PEN) != 0;  // the pen is set as the segment begins
}

void Motion::frame(uint16_t dt_ms, const Settings &s) {
  if (stopped_ || alarm_ != ALARM_NONE || hold_) return;  // the command holds still

  // Advance the stream clock by dt_ms, passing through segments shorter than what is left.
  uint32_t left = dt_ms;
  if (!seg_active_ && count_ > 0) pop_into_segment();
  while (seg_active_) {
    uint32_t remaining = (uint32_t)seg_ms_ - seg_t_;
    if (left < remaining) {
      seg_t_ = (uint16_t)(seg_t_ + left);
      break;
    }
    left -= remaining;
    if (seg_stream_ && stream_count_ > 0) stream_count_--;
    seg_active_ = false;
    if (count_ > 0) {
      pop_into_segment();
    } else {
      for (uint8_t j = 0; j < ARM3R_JOINTS; j++) from_[j] = to_[j];
      break;
    }
  }

  for (uint8_t j = 0; j < ARM3R_JOINTS; j++) {
    const JointCal &c = s.joint[j];
    int32_t target = to_[j];
    if (seg_active_) {
      // from + (to - from) * t / ms, with t / ms in 1/32768 (fits int32 for |to - from| <= 36000).
      int32_t frac = (int32_t)(((uint32_t)seg_t_ << 15) / seg_ms_);
      int32_t d = to_[j] - from_[j];
      target = from_[j] + (d >= 0 ? ((d * frac + 16384) >> 15) : -((-d * frac + 16384) >> 15));
    }
    // The target is clamped to the limits; the command then slews toward it. A command that
    // starts outside the limits (soft start from a measured pose) ramps in rather than jumping.
    target = clamp_i32(target, c.min, c.max);
    if (!seg_active_) to_[j] = from_[j] = target;
    int32_t step = (int32_t)(((uint32_t)c.vmax * dt_ms + 500) / 1000);
    if (step < 1) step = 1;
    cmd_[j] = slew(cmd_[j], target, step);
  }
}

void Motion::drop() {
  head_ = count_ = stream_count_ = 0;
  seg_active_ = seg_stream_ = false;
  for (uint8_t j = 0; j < ARM3R_JOINTS; j++) from_[j] = to_[j] = last_[j] = cmd_[j];
  last_pen_ = pen_;
}

void Motion::stop() {
  stopped_ = true;
  drop();
}

bool Motion::cancel() {
  if (stopped_ || alarm_ != ALARM_NONE) return false;
  hold_ = false;
  drop();
  return true;
}

void Motion::alarm(uint8_t code) {
  alarm_ = code;
  drop();
}

void Motion::clear() {
  stopped_ = false;
  alarm_ = ALARM_NONE;
  hold_ = false;
  drop();
}

void Motion::restart(const int32_t pose[ARM3R_JOINTS]) {
  for (uint8_t j = 0; j < ARM3R_JOINTS; j++) cmd_[j] = pose[j];
  pen_ = false;
  drop();
}

bool Motion::idle() const {
  if (seg_active_ || count_ > 0) return false;
  for (uint8_t j = 0; j < ARM3R_JOINTS; j++)
    if (cmd_[j] != to_[j]) return false;
  return true;
}

MotionState Motion::state() const {
  if (stopped_) return MS_STOP;
  if (alarm_ != ALARM_NONE) return MS_ALARM;
  if (hold_) return MS_HOLD;
  return idle() ? MS_IDLE : MS_RUN;
}
