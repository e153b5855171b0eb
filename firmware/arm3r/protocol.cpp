#include "protocol.h"
#include "calibration.h"
#include "config.h"
#include "lineio.h"

enum { EXEC_OK = 0, EXEC_ERROR = 1, EXEC_WAIT = 2 };

void Protocol::init() {
  expected_ = 0;
  numbering_ = false;
  synced_ = false;
  last_rx_ms_ = 0;
}

void Protocol::reply_error(const Error &e, bool numbered, uint32_t n) {
  report_error(w_, e, numbered, n);
  hal_.last_error(e.code);
}

LineResult Protocol::line(const char *buf, uint8_t len, uint8_t rx_err, bool before_cancel) {
  if (rx_err != ERR_NONE) {
    reply_error(make_error(rx_err), numbering_, expected_);
    return LINE_DONE;
  }
  Frame f;
  uint8_t fe = frame_parse(buf, len, &f);
  if (fe != ERR_NONE) {
    if (error_is_transmission(fe)) {
      // A damaged line may have been numbered: say which line is expected.
      bool looks_numbered = len >= 2 && (buf[0] == 'N' || buf[0] == 'n');
      if (looks_numbered) numbering_ = true;
      reply_error(make_error(fe), numbering_, expected_);
    } else {
      reply_error(make_error(fe), false, 0);  // intact but malformed number: not sequenced
    }
    return LINE_DONE;
  }
  if (!f.numbered && synced_) {
    // After N0 the host numbers every line: an unnumbered one is a fragment of a line split by
    // noise (a damaged CRC can end in "D", a valid command on its own). Never execute it.
    reply_error(make_error(ERR_NUMBER_REQUIRED), true, expected_);
    return LINE_DONE;
  }
  if (f.numbered) {
    numbering_ = true;
    if (f.n != 0 && f.n > expected_) {
      reply_error(make_error(ERR_SEQUENCE, F_NONE, (int32_t)f.n, (int32_t)expected_), true, expected_);
      return LINE_DONE;
    }
    if (f.n != 0 && f.n < expected_) {  // already accepted: acknowledge, do not execute again
      report_ok(w_, true, f.n, m_.free_slots(), hal_.rx_free());
      return LINE_DONE;
    }
  }
  Command c;
  Error e = make_error(command_parse(f.body, f.body_len, &c));
  uint8_t r = EXEC_ERROR;
  if (e.code == ERR_NONE) r = exec(c, &e, before_cancel);
  if (r == EXEC_WAIT) return LINE_WAIT;
  if (f.numbered) {
    expected_ = f.n + 1;
    if (f.n == 0) synced_ = true;
  }
  if (r == EXEC_OK)
    report_ok(w_, f.numbered, f.n, m_.free_slots(), hal_.rx_free());
  else
    reply_error(e, f.numbered, f.n);
  return LINE_DONE;
}

Error Protocol::check_angles(const int32_t *a) {
  for (uint8_t j = 0; j < ARM3R_JOINTS; j++) {
    const JointCal &c = s_.joint[j];
    if (a[j] < c.min || a[j] > c.max) return make_error(ERR_LIMIT, (uint8_t)(j + 1), a[j], c.min, c.max);
  }
  return make_error(ERR_NONE);
}

static Error range(uint8_t field, int32_t v, int32_t lo, int32_t hi) {
  if (v < lo || v > hi) return make_error(ERR_RANGE, field, v, lo, hi);
  return make_error(ERR_NONE);
}

uint8_t Protocol::exec(const Command &c, Error *e, bool before_cancel) {
  switch (c.op) {
    case OP_SETPOINT:
    case OP_MOVE:
    case OP_PEN_UP:
    case OP_PEN_DOWN:
      return exec_motion(c, e, before_cancel);
    case OP_HELP:
      report_help(w_);
      return EXEC_OK;
    case OP_INFO: {
      uint16_t avg, mx, load;
      hal_.loop_stats(&avg, &mx, &load);
      report_info(w_);
      report_loop(w_, avg, mx, load);
      return EXEC_OK;
    }
    case OP_CLEAR:
      m_.clear();
      report_msg(w_, MSG_CLEARED);
      return EXEC_OK;
    case OP_ENABLE: {
      *e = range(F_ON, c.arg[0], 0, 1);
      if (e->code) return EXEC_ERROR;
      int32_t pose[ARM3R_JOINTS];
      if (c.arg[0] && hal_.servos_enabled()) {
        report_msg(w_, MSG_SERVOS_ON);  // already on: nothing changes
      } else if (c.arg[0]) {
        // Soft start: the command starts where the arm is measured to be, then ramps.
        hal_.measured(pose);
        for (uint8_t j = 0; j < ARM3R_JOINTS; j++) {
          const JointCal &jc = s_.joint[j];
          if (pose[j] < jc.min - ARM3R_START_MARGIN || pose[j] > jc.max + ARM3R_START_MARGIN)
            pose[j] = m_.commanded()[j];
        }
        m_.restart(pose);
        hal_.servos_enable(true);
        report_msg(w_, MSG_SERVOS_ON);
      } else {
        hal_.servos_enable(false);
        for (uint8_t j = 0; j < ARM3R_JOINTS; j++) pose[j] = m_.commanded()[j];
        m_.restart(pose);
        int16_t p16[ARM3R_JOINTS];
        for (uint8_t j = 0; j < ARM3R_JOINTS; j++) p16[j] = (int16_t)pose[j];
        hal_.save_pose(p16);
        report_msg(w_, MSG_SERVOS_OFF);
      }
      return EXEC_OK;
    }
    default:
      return exec_setting(c, e);
  }
}

uint8_t Protocol::exec_motion(const Command &c, Error *e, bool before_cancel) {
  if (m_.stopped()) {
    *e = make_error(ERR_STOPPED);
    return EXEC_ERROR;
  }
  if (m_.alarm_code()) {
    *e = make_error(ERR_ALARM, F_NONE, m_.alarm_code());
    return EXEC_ERROR;
  }
  if (before_cancel) {
    *e = make_error(ERR_CANCELLED);
    return EXEC_ERROR;
  }
  if (!hal_.servos_enabled()) {
    *e = make_error(ERR_SERVOS_OFF);
    return EXEC_ERROR;
  }
  Setpoint sp;
  int32_t a[ARM3R_JOINTS];
  const int32_t *last = m_.last_target();
  if (c.op == OP_SETPOINT || c.op == OP_MOVE) {
    for (uint8_t j = 0; j < ARM3R_JOINTS; j++) a[j] = c.arg[j];
    *e = check_angles(a);
    if (e->code) return EXEC_ERROR;
  } else {
    for (uint8_t j = 0; j < ARM3R_JOINTS; j++) a[j] = last[j];
  }
  uint32_t ms;
  uint8_t flags;
  if (c.op == OP_SETPOINT) {
    *e = range(F_PEN, c.arg[3], 0, 1);
    if (e->code) return EXEC_ERROR;
    ms = s_.period;
    if (c.nargs > 4) {
      *e = range(F_MS, c.arg[4], 1, ARM3R_MAX_MS);
      if (e->code) return EXEC_ERROR;
      ms = (uint32_t)c.arg[4];
    }
    flags = (uint8_t)(SP_STREAM | (c.arg[3] ? SP_PEN : 0));
  } else if (c.op == OP_MOVE) {
    int32_t vmin = s_.joint[0].vmax;
    for (uint8_t j = 1; j < ARM3R_JOINTS; j++)
      if (s_.joint[j].vmax < vmin) vmin = s_.joint[j].vmax;
    int32_t speed = ARM3R_MOVE_SPEED < vmin ? ARM3R_MOVE_SPEED : vmin;
    if (c.nargs > 3) {
      *e = range(F_SPEED, c.arg[3], ARM3R_MIN_SPEED, vmin);
      if (e->code) return EXEC_ERROR;
      speed = c.arg[3];
    }
    int32_t dist = 0;
    for (uint8_t j = 0; j < ARM3R_JOINTS; j++) {
      int32_t d = a[j] - last[j];
      if (d < 0) d = -d;
      if (d > dist) dist = d;
    }
    ms = (uint32_t)((dist * 1000 + speed - 1) / speed);  // dist <= 36000: fits int32
    if (ms < 1) ms = 1;
    flags = m_.last_pen() ? SP_PEN : 0;
  } else {
    ms = s_.pen.settle ? s_.pen.settle : 1;
    flags = c.op == OP_PEN_DOWN ? SP_PEN : 0;
  }
  if (m_.free_slots() == 0) return EXEC_WAIT;
  for (uint8_t j = 0; j < ARM3R_JOINTS; j++) sp.a[j] = (int16_t)a[j];
  sp.ms = (uint16_t)ms;
  sp.flags = flags;
  m_.push(sp);
  return EXEC_OK;
}

// error:24 for joint j (1..3) at `angle` outside min..max, or no error.
static Error within_limits(uint8_t j, int32_t angle, int32_t min, int32_t max) {
  if (angle < min || angle > max) return make_error(ERR_LIMIT, j, angle, min, max);
  return make_error(ERR_NONE);
}

uint8_t Protocol::exec_setting(const Command &c, Error *e) {
  // Queries first: they need no idle arm.
  if (c.op == OP_PERIOD && c.nargs == 0) {
    report_period(w_, s_.period);
    return EXEC_OK;
  }
  if (c.op == OP_CAL && c.nargs == 0) {
    report_calibration(w_, s_);
    return EXEC_OK;
  }
  if (c.op == OP_LIMITS && c.nargs == 0) {
    report_limits(w_, s_);
    return EXEC_OK;
  }
  if (!m_.idle()) {
    *e = make_error(ERR_BUSY);
    return EXEC_ERROR;
  }
  const int32_t *a = c.arg;
  uint8_t maxj = (c.op == OP_CAL && c.nargs == 4) ? 4 : ARM3R_JOINTS;
  uint8_t minj = (c.op == OP_CAL && c.nargs == 4) ? 4 : 1;
  if (c.op == OP_CAL || c.op == OP_TABLE || c.op == OP_FEEDBACK || c.op == OP_LIMITS) {
    *e = range(F_JOINT, a[0], minj, maxj);
    if (e->code) return EXEC_ERROR;
  }
  JointCal *jc = (c.op == OP_CAL && maxj == 4) ? 0 : &s_.joint[(a[0] >= 1 && a[0] <= 3) ? a[0] - 1 : 0];
  switch (c.op) {
    case OP_PERIOD:
      *e = validate_period(a[0]);
      if (e->code) return EXEC_ERROR;
      s_.period = (uint16_t)a[0];
      return EXEC_OK;
    case OP_CAL:
      if (!jc) {
        *e = validate_pen_cal(a[1], a[2], a[3]);
        if (e->code) return EXEC_ERROR;
        s_.pen.up = (uint16_t)a[1];
        s_.pen.down = (uint16_t)a[2];
        s_.pen.settle = (uint16_t)a[3];
      } else {
        *e = validate_joint_cal(a[1], a[2], a[3], a[4]);
        if (e->code) return EXEC_ERROR;
        jc->offset = (int16_t)a[1];
        jc->dir = (int8_t)a[2];
        jc->uspd = (uint16_t)a[3];
        jc->center = (uint16_t)a[4];
      }
      return EXEC_OK;
    case OP_TABLE:
      *e = validate_corr(a + 1);
      if (e->code) return EXEC_ERROR;
      for (uint8_t k = 0; k < CAL_TABLE; k++) jc->corr[k] = (int16_t)a[k + 1];
      return EXEC_OK;
    case OP_FEEDBACK:
      *e = validate_feedback(a[1], a[2]);
      if (e->code) return EXEC_ERROR;
      jc->fb_lo = (uint16_t)a[1];
      jc->fb_hi = (uint16_t)a[2];
      return EXEC_OK;
    case OP_LIMITS:
      *e = validate_limits(a[1], a[2], a[3]);
      if (e->code) return EXEC_ERROR;
      // The arm stays inside its limits whatever they become: limits that would leave the
      // joint's commanded angle outside are refused (move it inside them first).
      *e = within_limits((uint8_t)a[0], m_.commanded()[a[0] - 1], a[1], a[2]);
      if (e->code) return EXEC_ERROR;
      jc->min = (int16_t)a[1];
      jc->max = (int16_t)a[2];
      jc->vmax = (uint16_t)a[3];
      return EXEC_OK;
    case OP_SAVE: {
      int16_t p16[ARM3R_JOINTS];
      for (uint8_t j = 0; j < ARM3R_JOINTS; j++) p16[j] = (int16_t)m_.commanded()[j];
      if (!hal_.save_settings(s_) || !hal_.save_pose(p16)) {
        *e = make_error(ERR_EEPROM);
        return EXEC_ERROR;
      }
      report_msg(w_, MSG_SETTINGS_SAVED);
      return EXEC_OK;
    }
    case OP_RESTORE: {
      // As for $L: the defaults' limits must hold the arm where it is.
      Settings d;
      settings_defaults(&d);
      for (uint8_t j = 0; j < ARM3R_JOINTS; j++) {
        *e = within_limits(j + 1, m_.commanded()[j], d.joint[j].min, d.joint[j].max);
        if (e->code) return EXEC_ERROR;
      }
      s_ = d;
      report_msg(w_, MSG_DEFAULTS_RESTORED);
      return EXEC_OK;
    }
    default:
      *e = make_error(ERR_UNKNOWN);
      return EXEC_ERROR;
  }
}

void Protocol::status(StatusData *out) {
  static int32_t measured[ARM3R_JOINTS];
  hal_.measured(measured);
  out->state = m_.state();
  out->commanded = m_.commanded();
  out->measured = measured;
  out->pen = m_.pen();
  out->queue_free = m_.free_slots();
  out->rx_free = hal_.rx_free();
  out->next_line = expected_;
  out->enabled = hal_.servos_enabled();
  out->alarm = m_.alarm_code();
}

void Protocol::realtime(uint8_t rt) {
  switch (rt) {
    case RT_STATUS: {
      StatusData s;
      status(&s);
      report_status(w_, s);
      break;
    }
    case RT_HOLD:
      if (!m_.held()) {
        m_.hold();
        report_msg(w_, MSG_HOLD);
      }
      break;
    case RT_RESUME:
      if (m_.held()) {
        m_.resume();
        report_msg(w_, MSG_RESUME);
      }
      break;
    case RT_STOP:
      if (!m_.stopped()) {
        m_.stop();
        report_msg(w_, MSG_STOPPED);
      }
      break;
    case RT_CANCEL: {
      // Drop the queue and hold where the command is now (no jump: the command stops where the
      // slew limit has brought it); unlike a stop nothing latches. A latched stop or alarm is left
      // as it is. Either way the status report that follows is the answer.
      if (m_.cancel()) report_msg(w_, MSG_CANCELLED);
      StatusData s;
      status(&s);
      report_status(w_, s);
      break;
    }
    default:
      break;
  }
}

void Protocol::tick(uint32_t now_ms, bool rx_seen) {
  if (rx_seen || !m_.streaming()) {
    last_rx_ms_ = now_ms;
    return;
  }
  if ((uint32_t)(now_ms - last_rx_ms_) >= ARM3R_WATCHDOG_MS && m_.alarm_code() == ALARM_NONE) {
    // The frame computed last may not be on the pins yet (it loads when its pulse begins, up to
    // 3 ms from now): were the alarm latched and reported first, that pulse would still change
    // after the ALARM line. So the pulse is let begin, then the command freezes where it is, and
    // only then is the alarm reported: from its first byte on, no servo pulse changes.
    hal_.servos_settle();
    m_.alarm(ALARM_HOST_SILENT);
    report_alarm(w_, ALARM_HOST_SILENT);
  }
}
