#include "report.h"
#include "command.h"
#include "config.h"
#include "crc16.h"

#define STR2(x) #x
#define STR(x) STR2(x)

static const char BANNER[] PROGMEM = ARM3R_NAME " " ARM3R_VERSION " proto:" STR(ARM3R_PROTOCOL)
    " caps:joints=" STR(ARM3R_JOINTS) ",pen,queue=" STR(ARM3R_QUEUE) ",rx=" STR(ARM3R_RX_SIZE)
    ",line=" STR(ARM3R_LINE_MAX) ",period=" STR(ARM3R_FRAME_MS) ",frame=" STR(ARM3R_FRAME_MS)
    ",watchdog=" STR(ARM3R_WATCHDOG_MS) ",feedback,lcd,eeprom,crc16";

static const char HELP[] PROGMEM =
    "[HELP:S a1 a2 a3 pen [ms]|M a1 a2 a3 [speed]|U|D|$P [ms]|$E 0/1|$X|$I|$C|$T|$F|$L|$S|$R|"
    "realtime ? ! ~ ^ 0x18]";

// Error texts, indexed by code (1..7, 20..30); the variable part is written by report_error.
static const char E1[] PROGMEM = "bad checksum";
static const char E2[] PROGMEM = "checksum missing";
static const char E3[] PROGMEM = "line number ";
static const char E4[] PROGMEM = "line too long";
static const char E5[] PROGMEM = "receive buffer overflow";
static const char E6[] PROGMEM = "bad character";
static const char E7[] PROGMEM = "line number required after N0";
static const char E20[] PROGMEM = "unknown command";
static const char E21[] PROGMEM = "bad number";
static const char E22[] PROGMEM = "wrong number of fields";
static const char E23[] PROGMEM = "";
static const char E24[] PROGMEM = "joint ";
static const char E25[] PROGMEM = "stopped, send $X to clear";
static const char E26[] PROGMEM = "alarm ";
static const char E27[] PROGMEM = "busy, wait until idle";
static const char E28[] PROGMEM = "servos off, send $E 1";
static const char E29[] PROGMEM = "EEPROM write failed";
static const char E30[] PROGMEM = "cancelled, not queued";
static const char EUNK[] PROGMEM = "error";

static const char *error_text(uint8_t code) {
  switch (code) {
    case 1: return E1;
    case 2: return E2;
    case 3: return E3;
    case 4: return E4;
    case 5: return E5;
    case 6: return E6;
    case 7: return E7;
    case 20: return E20;
    case 21: return E21;
    case 22: return E22;
    case 23: return E23;
    case 24: return E24;
    case 25: return E25;
    case 26: return E26;
    case 27: return E27;
    case 28: return E28;
    case 29: return E29;
    case 30: return E30;
    default: return EUNK;
  }
}

static const char FIELD_NAMES[][7] PROGMEM = {
    "value", "pen", "ms", "speed", "period", "joint", "on", "offset", "dir", "uspd", "center",
    "up", "down", "settle", "corr", "lo", "hi", "min", "max", "vmax", "hi"};

static const char MSGS[][32] PROGMEM = {
    "settings loaded",
    "settings invalid, defaults used",
    "settings saved",
    "defaults restored (not saved)",
    "stopped, send $X to clear",
    "cleared",
    "servos on",
    "servos off",
    "hold",
    "resume",
    "cancelled",
};

static const char STATES[][6] PROGMEM = {"Idle", "Run", "Hold", "Stop", "Alarm"};

const char *state_name(uint8_t state) { return STATES[state < 5 ? state : 0]; }

void Writer::ch(char c) {
  crc_ = crc16_update(crc_, (uint8_t)c);
  sink_((uint8_t)c);
}

void Writer::str_P(const char *pgm) {
  for (;;) {
    char c = (char)ARM3R_PGM_BYTE(pgm++);
    if (!c) return;
    ch(c);
  }
}

void Writer::num(int32_t v) {
  char buf[11];
  uint8_t n = 0;
  uint32_t u;
  if (v < 0) {
    ch('-');
    u = (uint32_t)(-(v + 1)) + 1u;
  } else {
    u = (uint32_t)v;
  }
  if (u > 0xFFFFu) {  // rare (line numbers past 65535): divide
    do {
      buf[n++] = (char)('0' + u % 10);
      u /= 10;
    } while (u);
    while (n) ch(buf[--n]);
    return;
  }
  // 16-bit, by subtracting powers of ten: no division, which the AVR does in software.
  static const uint16_t POW10[4] = {10000, 1000, 100, 10};
  uint16_t s = (uint16_t)u;
  bool started = false;
  for (uint8_t k = 0; k < 4; k++) {
    char d = '0';
    while (s >= POW10[k]) {
      s = (uint16_t)(s - POW10[k]);
      d++;
    }
    if (d != '0' || started) {
      ch(d);
      started = true;
    }
  }
  ch((char)('0' + s));
}

void Writer::end() {
  static const char HEX[] PROGMEM = "0123456789ABCDEF";
  uint16_t c = crc_;
  sink_('*');
  for (int8_t shift = 12; shift >= 0; shift -= 4) sink_(ARM3R_PGM_BYTE(&HEX[(c >> shift) & 0xF]));
  sink_('\n');
  crc_ = CRC16_INIT;
}

void report_banner(Writer &w) {
  w.str_P(BANNER);
  w.end();
}

void report_info(Writer &w) {
  w.str_P(PSTR("[INFO:"));
  w.str_P(BANNER);
  w.ch(']');
  w.end();
}

void report_loop(Writer &w, uint16_t avg_us, uint16_t max_us, uint16_t load_permille) {
  w.str_P(PSTR("[LOOP:"));
  w.num(avg_us);
  w.ch(' ');
  w.num(max_us);
  w.ch(' ');
  w.num(load_permille);
  w.ch(']');
  w.end();
}

void report_help(Writer &w) {
  w.str_P(HELP);
  w.end();
}

void report_ok(Writer &w, bool numbered, uint32_t n, uint8_t queue_free, uint8_t rx_free) {
  w.str_P(PSTR("ok"));
  if (numbered) {
    w.str_P(PSTR(" N"));
    w.num((int32_t)n);
  }
  w.str_P(PSTR(" Q"));
  w.num(queue_free);
  w.str_P(PSTR(" R"));
  w.num(rx_free);
  w.end();
}

static void range_text(Writer &w, int32_t v, int32_t lo, int32_t hi) {
  w.num(v);
  w.str_P(PSTR(" outside "));
  w.num(lo);
  w.str_P(PSTR(".."));
  w.num(hi);
}

void report_error(Writer &w, const Error &e, bool numbered, uint32_t n) {
  w.str_P(PSTR("error:"));
  w.num(e.code);
  if (numbered) {
    w.str_P(PSTR(" N"));
    w.num((int32_t)n);
  }
  w.ch(' ');
  w.str_P(error_text(e.code));
  switch (e.code) {
    case ERR_SEQUENCE:  // "line number 5, expected 4"
      w.num(e.v);
      w.str_P(PSTR(", expected "));
      w.num(e.lo);
      break;
    case ERR_RANGE:  // "dir 2 outside -1..1", "lo and hi must differ"
      if (e.field == F_LOHI) {
        w.str_P(PSTR("lo and hi must differ"));
        break;
      }
      w.str_P(FIELD_NAMES[e.field < sizeof(FIELD_NAMES) / sizeof(FIELD_NAMES[0]) ? e.field : 0]);
      w.ch(' ');
      range_text(w, e.v, e.lo, e.hi);
      break;
    case ERR_LIMIT:  // "joint 2 angle -13000 outside -12000..0"
      w.num(e.field);
      w.str_P(PSTR(" angle "));
      range_text(w, e.v, e.lo, e.hi);
      break;
    case ERR_ALARM:  // "alarm 1, send $X to clear"
      w.num(e.v);
      w.str_P(PSTR(", send $X to clear"));
      break;
    default:
      break;
  }
  w.end();
}

static void triple(Writer &w, const int32_t *v) {
  for (uint8_t j = 0; j < ARM3R_JOINTS; j++) {
    if (j) w.ch(',');
    w.num(v[j]);
  }
}

void report_status(Writer &w, const StatusData &s) {
  w.ch('<');
  w.str_P(state_name(s.state));
  w.str_P(PSTR("|C:"));
  triple(w, s.commanded);
  w.str_P(PSTR("|F:"));
  triple(w, s.measured);
  w.str_P(PSTR("|P:"));
  w.num(s.pen ? 1 : 0);
  w.str_P(PSTR("|Q:"));
  w.num(s.queue_free);
  w.str_P(PSTR("|R:"));
  w.num(s.rx_free);
  w.str_P(PSTR("|N:"));
  w.num((int32_t)s.next_line);
  w.str_P(PSTR("|E:"));
  w.num(s.enabled ? 1 : 0);
  w.str_P(PSTR("|A:"));
  w.num(s.alarm);
  w.ch('>');
  w.end();
}

void report_alarm(Writer &w, uint8_t code) {
  w.str_P(PSTR("ALARM:"));
  w.num(code);
  w.ch(' ');
  w.str_P(code == ALARM_HOST_SILENT ? PSTR("host silent") : PSTR("fault"));
  w.end();
}

void report_msg(Writer &w, uint8_t msg) {
  w.str_P(PSTR("[MSG:"));
  w.str_P(MSGS[msg < sizeof(MSGS) / sizeof(MSGS[0]) ? msg : 0]);
  w.ch(']');
  w.end();
}

void report_period(Writer &w, uint16_t ms) {
  w.str_P(PSTR("[PERIOD:"));
  w.num(ms);
  w.ch(']');
  w.end();
}

static void open_tag(Writer &w, const char *tag, uint8_t j) {
  w.ch('[');
  w.str_P(tag);
  w.ch(':');
  w.num(j);
}

static void field(Writer &w, int32_t v) {
  w.ch(' ');
  w.num(v);
}

void report_calibration(Writer &w, const Settings &s) {
  for (uint8_t j = 0; j < ARM3R_JOINTS; j++) {
    const JointCal &c = s.joint[j];
    open_tag(w, PSTR("CAL"), (uint8_t)(j + 1));
    field(w, c.offset);
    field(w, c.dir);
    field(w, c.uspd);
    field(w, c.center);
    w.ch(']');
    w.end();
  }
  open_tag(w, PSTR("CAL"), 4);
  field(w, s.pen.up);
  field(w, s.pen.down);
  field(w, s.pen.settle);
  w.ch(']');
  w.end();
  for (uint8_t j = 0; j < ARM3R_JOINTS; j++) {
    open_tag(w, PSTR("TAB"), (uint8_t)(j + 1));
    for (uint8_t k = 0; k < CAL_TABLE; k++) field(w, s.joint[j].corr[k]);
    w.ch(']');
    w.end();
  }
  for (uint8_t j = 0; j < ARM3R_JOINTS; j++) {
    open_tag(w, PSTR("FB"), (uint8_t)(j + 1));
    field(w, s.joint[j].fb_lo);
    field(w, s.joint[j].fb_hi);
    w.ch(']');
    w.end();
  }
}

void report_limits(Writer &w, const Settings &s) {
  for (uint8_t j = 0; j < ARM3R_JOINTS; j++) {
    const JointCal &c = s.joint[j];
    open_tag(w, PSTR("LIM"), (uint8_t)(j + 1));
    field(w, c.min);
    field(w, c.max);
    field(w, c.vmax);
    w.ch(']');
    w.end();
  }
}
