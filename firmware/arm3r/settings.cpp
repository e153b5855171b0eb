#include "settings.h"
#include "crc16.h"

static const int16_t DEF_OFFSET[3] = {9000, -9000, 9000};
static const int8_t DEF_DIR[3] = {1, -1, 1};
static const int16_t DEF_MIN[3] = {0, -12000, 0};
static const int16_t DEF_MAX[3] = {18000, 0, 15000};
static const int16_t DEF_POSE[3] = {9000, -9000, 9000};

void settings_defaults(Settings *s) {
  for (uint8_t j = 0; j < ARM3R_JOINTS; j++) {
    JointCal &c = s->joint[j];
    c.offset = DEF_OFFSET[j];
    c.dir = DEF_DIR[j];
    c.uspd = 1000;  // 10.00 us per degree (MG995: 600..2400 us over 180 degrees)
    c.center = 1500;
    for (uint8_t k = 0; k < CAL_TABLE; k++) c.corr[k] = 0;
    c.fb_lo = 102;  // 0.5 V at u = -90
    c.fb_hi = 921;  // 4.5 V at u = +90
    c.min = DEF_MIN[j];
    c.max = DEF_MAX[j];
    c.vmax = 20000;  // 200 deg/s
  }
  s->pen.up = 1200;
  s->pen.down = 1800;
  s->pen.settle = 250;
  s->period = ARM3R_FRAME_MS;
}

void settings_default_pose(int16_t pose[ARM3R_JOINTS]) {
  for (uint8_t j = 0; j < ARM3R_JOINTS; j++) pose[j] = DEF_POSE[j];
}

static Error range(uint8_t field, int32_t v, int32_t lo, int32_t hi) {
  if (v < lo || v > hi) return make_error(ERR_RANGE, field, v, lo, hi);
  return make_error(ERR_NONE);
}

#define CHECK(e)                            \
  do {                                      \
    Error e_ = (e);                         \
    if (e_.code != ERR_NONE) return e_;     \
  } while (0)

Error validate_joint_cal(int32_t offset, int32_t dir, int32_t uspd, int32_t center) {
  CHECK(range(F_OFFSET, offset, -18000, 18000));
  if (dir != 1 && dir != -1) return make_error(ERR_RANGE, F_DIR, dir, -1, 1);
  CHECK(range(F_USPD, uspd, 500, 2000));
  return range(F_CENTER, center, 1000, 2000);
}

Error validate_pen_cal(int32_t up, int32_t down, int32_t settle) {
  CHECK(range(F_UP, up, ARM3R_PULSE_MIN_US, ARM3R_PULSE_MAX_US));
  CHECK(range(F_DOWN, down, ARM3R_PULSE_MIN_US, ARM3R_PULSE_MAX_US));
  return range(F_SETTLE, settle, 0, 5000);
}

Error validate_corr(const int32_t c[CAL_TABLE]) {
  for (uint8_t k = 0; k < CAL_TABLE; k++) CHECK(range(F_CORR, c[k], -200, 200));
  return make_error(ERR_NONE);
}

Error validate_feedback(int32_t lo, int32_t hi) {
  CHECK(range(F_LO, lo, 0, 1023));
  CHECK(range(F_HI, hi, 0, 1023));
  if (lo == hi) return make_error(ERR_RANGE, F_LOHI, hi, lo, lo);
  return make_error(ERR_NONE);
}

Error validate_limits(int32_t min, int32_t max, int32_t vmax) {
  CHECK(range(F_MIN, min, -18000, 17999));
  CHECK(range(F_MAX, max, min + 1, 18000));
  return range(F_VMAX, vmax, 1000, 60000);
}

Error validate_period(int32_t ms) { return range(F_PERIOD, ms, 5, 1000); }

Error validate_settings(const Settings *s) {
  for (uint8_t j = 0; j < ARM3R_JOINTS; j++) {
    const JointCal &c = s->joint[j];
    CHECK(validate_joint_cal(c.offset, c.dir, c.uspd, c.center));
    int32_t t[CAL_TABLE];
    for (uint8_t k = 0; k < CAL_TABLE; k++) t[k] = c.corr[k];
    CHECK(validate_corr(t));
    CHECK(validate_feedback(c.fb_lo, c.fb_hi));
    CHECK(validate_limits(c.min, c.max, c.vmax));
  }
  CHECK(validate_pen_cal(s->pen.up, s->pen.down, s->pen.settle));
  return validate_period(s->period);
}

// Little-endian byte packing, so the record is the same whatever the compiler's struct layout.
struct Packer {
  uint8_t *p;
  void u8(uint8_t v) { *p++ = v; }
  void u16(uint16_t v) {
    *p++ = (uint8_t)(v & 0xFF);
    *p++ = (uint8_t)(v >> 8);
  }
};
struct Unpacker {
  const uint8_t *p;
  uint8_t u8() { return *p++; }
  uint16_t u16() {
    uint16_t v = (uint16_t)(p[0] | (p[1] << 8));
    p += 2;
    return v;
  }
};

void settings_pack(const Settings *s, uint8_t out[SETTINGS_RECORD]) {
  Packer w = {out};
  w.u8('A');
  w.u8('3');
  w.u8(SETTINGS_VERSION);
  w.u8(SETTINGS_PAYLOAD);
  for (uint8_t j = 0; j < ARM3R_JOINTS; j++) {
    const JointCal &c = s->joint[j];
    w.u16((uint16_t)c.offset);
    w.u8((uint8_t)c.dir);
    w.u16(c.uspd);
    w.u16(c.center);
    for (uint8_t k = 0; k < CAL_TABLE; k++) w.u16((uint16_t)c.corr[k]);
    w.u16(c.fb_lo);
    w.u16(c.fb_hi);
    w.u16((uint16_t)c.min);
    w.u16((uint16_t)c.max);
    w.u16(c.vmax);
  }
  w.u16(s->pen.up);
  w.u16(s->pen.down);
  w.u16(s->pen.settle);
  w.u16(s->period);
  w.u16(crc16(out, SETTINGS_RECORD - 2));
}

bool settings_unpack(const uint8_t in[SETTINGS_RECORD], Settings *s) {
  if (in[0] != 'A' || in[1] != '3' || in[2] != SETTINGS_VERSION || in[3] != SETTINGS_PAYLOAD) return false;
  uint16_t crc = (uint16_t)(in[SETTINGS_RECORD - 2] | (in[SETTINGS_RECORD - 1] << 8));
  if (crc16(in, SETTINGS_RECORD - 2) != crc) return false;
  Settings t;
  Unpacker r = {in + 4};
  for (uint8_t j = 0; j < ARM3R_JOINTS; j++) {
    JointCal &c = t.joint[j];
    c.offset = (int16_t)r.u16();
    c.dir = (int8_t)r.u8();
    c.uspd = r.u16();
    c.center = r.u16();
    for (uint8_t k = 0; k < CAL_TABLE; k++) c.corr[k] = (int16_t)r.u16();
    c.fb_lo = r.u16();
    c.fb_hi = r.u16();
    c.min = (int16_t)r.u16();
    c.max = (int16_t)r.u16();
    c.vmax = r.u16();
  }
  t.pen.up = r.u16();
  t.pen.down = r.u16();
  t.pen.settle = r.u16();
  t.period = r.u16();
  if (validate_settings(&t).code != ERR_NONE) return false;
  *s = t;
  return true;
}

void pose_pack(const int16_t pose[ARM3R_JOINTS], uint8_t out[POSE_RECORD]) {
  Packer w = {out};
  w.u8('P');
  w.u8(SETTINGS_VERSION);
  for (uint8_t j = 0; j < ARM3R_JOINTS; j++) w.u16((uint16_t)pose[j]);
  w.u16(crc16(out, POSE_RECORD - 2));
}

bool pose_unpack(const uint8_t in[POSE_RECORD], int16_t pose[ARM3R_JOINTS]) {
  if (in[0] != 'P' || in[1] != SETTINGS_VERSION) return false;
  uint16_t crc = (uint16_t)(in[POSE_RECORD - 2] | (in[POSE_RECORD - 1] << 8));
  if (crc16(in, POSE_RECORD - 2) != crc) return false;
  Unpacker r = {in + 2};
  for (uint8_t j = 0; j < ARM3R_JOINTS; j++) pose[j] = (int16_t)r.u16();
  return true;
}
