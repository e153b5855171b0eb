// Unit tests of the plain-C++ core: checksum and framing, command syntax, receive-side byte
// handling, calibration maths, settings records.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <string>
#include <vector>

#include "calibration.h"
#include "command.h"
#include "crc16.h"
#include "display.h"
#include "error.h"
#include "frame.h"
#include "lineio.h"
#include "settings.h"

static uint16_t crc_of(const std::string &s) { return crc16(s.data(), s.size()); }

TEST(Crc16, CheckValueAndIncrementalUpdate) {
  EXPECT_EQ(crc_of("123456789"), 0x29B1);
  uint16_t c = CRC16_INIT;
  for (char ch : std::string("123456789")) c = crc16_update(c, (uint8_t)ch);
  EXPECT_EQ(c, 0x29B1);
}

static std::string framed(const std::string &text) {
  char hex[6];
  snprintf(hex, sizeof hex, "*%04X", crc_of(text));
  return text + hex;
}

TEST(Frame, NumberedLineWithChecksum) {
  std::string l = framed("N42 S 1 2 3 0");
  Frame f;
  ASSERT_EQ(frame_parse(l.data(), (uint8_t)l.size(), &f), ERR_NONE);
  EXPECT_TRUE(f.numbered);
  EXPECT_TRUE(f.checked);
  EXPECT_EQ(f.n, 42u);
  EXPECT_EQ(std::string(f.body, f.body_len), "S 1 2 3 0");
}

TEST(Frame, EverySingleByteChangeIsDetected) {
  std::string l = framed("N7 S 9000 -4500 3000 1 20");
  for (size_t i = 0; i < l.size(); i++) {
    for (int b = 0x20; b <= 0x7E; b++) {
      if ((char)b == l[i]) continue;
      std::string d = l;
      d[i] = (char)b;
      Frame f;
      uint8_t e = frame_parse(d.data(), (uint8_t)d.size(), &f);
      // Either rejected by the frame, or (a change that removed the number) not numbered and
      // then rejected by the checksum: never an intact numbered line.
      EXPECT_NE(e, ERR_NONE) << "change at " << i << " to '" << (char)b << "': " << d;
    }
  }
}

TEST(Frame, PlainLinesNeedNoChecksumButNumberedOnesDo) {
  Frame f;
  const char *plain = "M 9000 -9000 9000";
  EXPECT_EQ(frame_parse(plain, (uint8_t)strlen(plain), &f), ERR_NONE);
  EXPECT_FALSE(f.numbered);
  EXPECT_FALSE(f.checked);
  const char *numbered = "N3 M 9000 -9000 9000";
  EXPECT_EQ(frame_parse(numbered, (uint8_t)strlen(numbered), &f), ERR_NO_CHECKSUM);
}

TEST(Command, WordsAndFieldCounts) {
  Command c;
  const char *s = "s 1 -2 +3 1 40";
  ASSERT_EQ(command_parse(s, (uint8_t)strlen(s), &c), ERR_NONE);
  EXPECT_EQ(c.op, OP_SETPOINT);
  ASSERT_EQ(c.nargs, 5);
  EXPECT_EQ(c.arg[1], -2);
  EXPECT_EQ(c.arg[2], 3);
  const char *bad[] = {"", "   ", "Z", "$Z", "S 1 2 3", "$C 1 2 3", "$T 1", "S 1 2 3 4 5 6 7 8 9"};
  for (const char *b : bad) EXPECT_NE(command_parse(b, (uint8_t)strlen(b), &c), ERR_NONE) << b;
  const char *big = "S 999999999 -999999999 0 0";
  ASSERT_EQ(command_parse(big, (uint8_t)strlen(big), &c), ERR_NONE);
  EXPECT_EQ(c.arg[0], 999999999);
  const char *over = "S 1000000000 0 0 0";
  EXPECT_EQ(command_parse(over, (uint8_t)strlen(over), &c), ERR_NUMBER);
}

TEST(RxFilter, RealtimeBytesCountOnlyAtTheStartOfALine) {
  RxFilter f;
  f.init();
  EXPECT_EQ(f.feed('?'), RT_STATUS);
  EXPECT_EQ(f.feed('^'), RT_STOP);  // after another real-time byte
  EXPECT_EQ(f.feed('S'), RT_NONE);
  EXPECT_EQ(f.feed('!'), RT_NONE);  // inside a line: an ordinary character
  EXPECT_EQ(f.feed('^'), RT_NONE);
  EXPECT_EQ(f.feed('\n'), RT_NONE);
  EXPECT_EQ(f.feed('!'), RT_HOLD);
  EXPECT_EQ(f.feed('~'), RT_RESUME);
  EXPECT_EQ(f.feed('\r'), RT_NONE);
  EXPECT_EQ(f.feed('^'), RT_STOP);
  EXPECT_EQ(f.feed(0x18), RT_CANCEL);  // the cancel byte, like the others at a line start
  EXPECT_EQ(f.feed('N'), RT_NONE);
  EXPECT_EQ(f.feed(0x18), RT_NONE);  // inside a line: an ordinary (bad) character
}

TEST(RxFilter, NoSingleBitFlipTurnsOneRealtimeByteIntoAnother) {
  // The cancel byte was chosen so (docs/protocol.md 4): a flipped bit in any real-time byte, or in
  // a byte that starts a line (N, LF, CR), never makes a different real-time command, and no
  // real-time byte is one of the in-ring marks.
  const uint8_t rt[] = {RT_STATUS, RT_HOLD, RT_RESUME, RT_STOP, RT_CANCEL};
  for (uint8_t a : rt) {
    EXPECT_NE(a, RX_FRAMING_BYTE);
    for (int bit = 0; bit < 8; bit++) {
      uint8_t flipped = (uint8_t)(a ^ (1u << bit));
      if (a == RT_CANCEL || flipped == RT_CANCEL) {
        for (uint8_t b : rt) EXPECT_NE(flipped, b) << "0x" << std::hex << (int)a << " bit " << bit;
      }
    }
  }
  for (uint8_t start : {(uint8_t)'N', (uint8_t)'n', (uint8_t)'\n', (uint8_t)'\r', (uint8_t)'$'})
    for (int bit = 0; bit < 8; bit++) EXPECT_NE((uint8_t)(start ^ (1u << bit)), RT_CANCEL);
  EXPECT_TRUE(RT_CANCEL < 0x20);  // not printable: nobody types it in a line
}

static LineAssembler feed_all(const std::string &bytes, int *lines) {
  LineAssembler a;
  a.init();
  *lines = 0;
  LineAssembler last;
  last.init();
  for (char ch : bytes) {
    if (a.feed((uint8_t)ch)) {
      (*lines)++;
      last = a;
      a.init();
    }
  }
  return last;
}

TEST(LineAssembler, LinesEmptyLinesAndErrors) {
  int n;
  LineAssembler a = feed_all("M 1 2 3\r\n\n\r", &n);
  EXPECT_EQ(n, 1);  // CR LF and empty lines give no extra line
  EXPECT_EQ(std::string(a.buf, a.len), "M 1 2 3");
  EXPECT_EQ(a.err, ERR_NONE);
  a = feed_all(std::string("M 1\x07 2\n"), &n);
  EXPECT_EQ(a.err, ERR_BAD_CHAR);
  a = feed_all(std::string(ARM3R_LINE_MAX + 5, 'x') + "\n", &n);
  EXPECT_EQ(n, 1);
  EXPECT_EQ(a.err, ERR_TOO_LONG);
  a = feed_all(std::string("M") + (char)RX_FRAMING_BYTE + "\n", &n);
  EXPECT_EQ(a.err, ERR_BAD_CHAR);
  // docs/protocol.md 3: any byte outside 0x20..0x7E is a bad character, 0x01 included (it was
  // once the ring's in-band overflow mark and answered error 5).
  for (int b = 0; b < 0x100; b++) {
    if (b == '\n' || b == '\r' || (b >= 0x20 && b <= 0x7E)) continue;
    a = feed_all(std::string("M 1") + (char)b + " 2\n", &n);
    EXPECT_EQ(n, 1) << "byte 0x" << std::hex << b;
    EXPECT_EQ(a.err, ERR_BAD_CHAR) << "byte 0x" << std::hex << b;
  }
}

// The receive path as the firmware runs it: the interrupt puts bytes in the ring (all of `burst`
// before the main loop takes any, as when the loop is busy), then the loop assembles lines.
struct RxPath {
  RxRing ring;
  LineAssembler line;
  std::vector<std::pair<std::string, uint8_t>> lines;  // text and receive error
  RxPath() {
    ring.init();
    line.init();
  }
  void burst(const std::string &bytes, bool overrun_first = false) {
    for (size_t i = 0; i < bytes.size(); i++) ring.receive((uint8_t)bytes[i], overrun_first && i == 0);
  }
  void drain() {
    bool lost;
    int16_t b;
    while ((b = ring.take(&lost)) >= 0) {
      if (line.feed((uint8_t)b, lost)) {
        lines.emplace_back(std::string(line.buf, line.len), line.err);
        line.init();
      }
    }
  }
};

TEST(RxRing, KeepsEveryByteValueAndFlagsLostBytesOutOfBand) {
  RxPath p;
  std::string all;
  for (int b = 0; b < 0x100; b++)
    if (b != '\n' && b != '\r') all += (char)b;
  // 254 bytes: more than the ring holds, so in two bursts, each taken before the next.
  for (size_t at = 0; at < all.size(); at += 100) {
    p.burst(all.substr(at, 100));
    bool lost;
    for (size_t i = at; i < std::min(all.size(), at + 100); i++) {
      EXPECT_EQ(p.ring.take(&lost), (int16_t)(uint8_t)all[i]);
      EXPECT_FALSE(lost);
    }
  }
  EXPECT_EQ(p.ring.free_bytes(), ARM3R_RX_SIZE);
  // A 0x01 in a line is a bad character (error 6), not an overflow.
  p.burst("N7 S 9000 -9000 9000 0\x01*0AD8\n");
  p.drain();
  ASSERT_EQ(p.lines.size(), 1u);
  EXPECT_EQ(p.lines[0].second, ERR_BAD_CHAR);
}

TEST(RxRing, ALineThatDidNotFitIsAnOverflowAndTheNextLineIsIntact) {
  RxPath p;
  // 60 + 1 bytes fit; the second line's 100 bytes meet a full ring (one slot kept for its end).
  p.burst(std::string(60, 'a') + "\n" + std::string(100, 'b') + "\n");
  EXPECT_EQ(p.ring.free_bytes(), 0);
  p.drain();
  p.burst("M 1 2 3\n");
  p.drain();
  ASSERT_EQ(p.lines.size(), 3u);
  EXPECT_EQ(p.lines[0].first, std::string(60, 'a'));
  EXPECT_EQ(p.lines[0].second, ERR_NONE);
  EXPECT_EQ(p.lines[1].second, ERR_OVERFLOW);
  EXPECT_EQ(p.lines[1].first, std::string(ARM3R_RX_SIZE - 61 - 1, 'b'));  // what fitted, refused
  EXPECT_EQ(p.lines[2].first, "M 1 2 3");
  EXPECT_EQ(p.lines[2].second, ERR_NONE);
}

TEST(RxRing, NoRoomForTheLineEndMergesIntoTheNextLineFlagged) {
  RxPath p;
  p.burst(std::string(ARM3R_RX_SIZE - 1, 'a') + "\n");  // fills the ring exactly
  p.burst("M 1\n");                                    // no room at all: dropped, end too
  p.drain();
  p.burst("M 2\nM 3\n");
  p.drain();
  ASSERT_EQ(p.lines.size(), 3u);
  EXPECT_EQ(p.lines[0].second, ERR_TOO_LONG);  // 127 bytes: longer than a line may be
  // "M 1" was lost with its end, so the ring drops bytes until a line end fits: "M 2" is refused
  // with the flag (one error 5 for the two lines; the host resends from the expected number).
  EXPECT_EQ(p.lines[1].first, "");
  EXPECT_EQ(p.lines[1].second, ERR_OVERFLOW);
  EXPECT_EQ(p.lines[2].first, "M 3");
  EXPECT_EQ(p.lines[2].second, ERR_NONE);
}

TEST(RxRing, AHardwareOverrunRefusesThatLineOnly) {
  RxPath p;
  p.burst("M 1 2 3\n");
  p.burst("M 4 5 6\n", true);  // the UART lost a byte before 'M'
  p.burst("M 7 8 9\n");
  p.drain();
  ASSERT_EQ(p.lines.size(), 3u);
  EXPECT_EQ(p.lines[0].second, ERR_NONE);
  EXPECT_EQ(p.lines[1].second, ERR_OVERFLOW);
  EXPECT_EQ(p.lines[1].first, "");  // the rest of a damaged line is dropped
  EXPECT_EQ(p.lines[2].second, ERR_NONE);
}

class Cal : public ::testing::Test {
 protected:
  void SetUp() override { settings_defaults(&s); }
  Settings s;
};

static double ticks_to_us(uint16_t t) { return t / 2.0; }

TEST_F(Cal, DefaultsGiveTheDocumentedPulses) {
  // docs/protocol.md 5.4: joint 1 at 90 deg is 1500 us, at 0 deg 600 us; joint 2 (reversed) at
  // -90 deg is 1500 us, at 0 deg 600 us and at -120 deg 1800 us (servo angle = -theta2).
  EXPECT_EQ(ticks_to_us(cal_ticks(&s.joint[0], 9000)), 1500);
  EXPECT_EQ(ticks_to_us(cal_ticks(&s.joint[0], 0)), 600);
  EXPECT_EQ(ticks_to_us(cal_ticks(&s.joint[0], 18000)), 2400);
  EXPECT_EQ(ticks_to_us(cal_ticks(&s.joint[1], -9000)), 1500);
  EXPECT_EQ(ticks_to_us(cal_ticks(&s.joint[1], 0)), 600);
  EXPECT_EQ(ticks_to_us(cal_ticks(&s.joint[1], -12000)), 1800);
  EXPECT_EQ(ticks_to_us(cal_ticks(&s.joint[2], 15000)), 2100);
}

TEST_F(Cal, HundredthsOfADegreeReachThePulse) {
  // 10 us/deg: 0.05 deg is 0.5 us, one timer tick.
  EXPECT_EQ(cal_ticks(&s.joint[0], 9005) - cal_ticks(&s.joint[0], 9000), 1);
  for (int32_t a = 0; a <= 18000; a += 7) {
    double want = 1500 + 10.0 * (a - 9000) / 100.0;
    EXPECT_NEAR(ticks_to_us(cal_ticks(&s.joint[0], a)), want, 0.25) << a;
  }
}

TEST_F(Cal, CorrectionTableIsLinearBetweenPoints) {
  JointCal c = s.joint[0];
  int16_t t[CAL_TABLE] = {-20, -10, 0, 10, 40, 0, 0};
  memcpy(c.corr, t, sizeof t);
  EXPECT_EQ(cal_correction(&c, -9000), -2000);
  EXPECT_EQ(cal_correction(&c, -12000), -2000);  // constant beyond -90
  EXPECT_EQ(cal_correction(&c, -7500), -1500);   // halfway between -20 and -10 us
  EXPECT_EQ(cal_correction(&c, 0), 1000);
  EXPECT_EQ(cal_correction(&c, 1000), 2000);     // a third of the way from 10 to 40
  EXPECT_EQ(cal_correction(&c, 9000), 0);
  EXPECT_EQ(cal_correction(&c, 20000), 0);
  // In the pulse: theta = offset + 10 deg -> u = 10 deg -> 1600 us + 20 us.
  EXPECT_EQ(ticks_to_us(cal_ticks(&c, 10000)), 1620);
}

TEST_F(Cal, DirectionAndAbsoluteClamp) {
  JointCal c = s.joint[0];
  c.dir = -1;
  EXPECT_EQ(ticks_to_us(cal_ticks(&c, 10000)), 1400);
  c.uspd = 2000;
  EXPECT_EQ(ticks_to_us(cal_ticks(&c, 18000)), ARM3R_PULSE_MIN_US);  // 1500 - 1800 -> clamped
  c.dir = 1;
  EXPECT_EQ(ticks_to_us(cal_ticks(&c, 18000)), ARM3R_PULSE_MAX_US);
  EXPECT_EQ(cal_ticks_us(100), 2 * ARM3R_PULSE_MIN_US);
  EXPECT_EQ(cal_ticks_us(1800), 3600);
}

TEST_F(Cal, FeedbackMapsAdcToAngle) {
  const JointCal &c = s.joint[0];  // lo 102 at u = -90 (theta 0), hi 921 at u = +90 (theta 180)
  EXPECT_EQ(cal_feedback_angle(&c, 102 * 16), 0);
  EXPECT_EQ(cal_feedback_angle(&c, 921 * 16), 18000);
  EXPECT_NEAR(cal_feedback_angle(&c, (102 + 921) * 8), 9000, 1);
  const JointCal &r = s.joint[1];  // reversed: theta = -90 - u
  EXPECT_EQ(cal_feedback_angle(&r, 102 * 16), 0);
  EXPECT_EQ(cal_feedback_angle(&r, 921 * 16), -18000);
  JointCal flipped = c;
  flipped.fb_lo = 921;
  flipped.fb_hi = 102;
  EXPECT_EQ(cal_feedback_angle(&flipped, 921 * 16), 0);
  EXPECT_EQ(cal_feedback_angle(&flipped, 102 * 16), 18000);
}

TEST_F(Cal, DivRoundHalvesAwayFromZero) {
  EXPECT_EQ(div_round(5, 10), 1);
  EXPECT_EQ(div_round(-5, 10), -1);
  EXPECT_EQ(div_round(4, 10), 0);
  EXPECT_EQ(div_round(-14, 10), -1);
}

TEST(Settings, RecordRoundTripAndCorruption) {
  Settings s, t;
  settings_defaults(&s);
  s.joint[1].corr[3] = -17;
  s.pen.settle = 400;
  uint8_t rec[SETTINGS_RECORD];
  settings_pack(&s, rec);
  ASSERT_TRUE(settings_unpack(rec, &t));
  uint8_t rec2[SETTINGS_RECORD];
  settings_pack(&t, rec2);
  EXPECT_EQ(memcmp(rec, rec2, SETTINGS_RECORD), 0);
  EXPECT_EQ(t.joint[1].corr[3], -17);
  for (size_t i = 0; i < SETTINGS_RECORD; i++) {
    uint8_t bad[SETTINGS_RECORD];
    memcpy(bad, rec, sizeof bad);
    bad[i] ^= 0x10;
    Settings u;
    settings_defaults(&u);
    EXPECT_FALSE(settings_unpack(bad, &u)) << "byte " << i;
  }
  uint8_t blank[SETTINGS_RECORD];
  memset(blank, 0xFF, sizeof blank);  // a new board's EEPROM
  EXPECT_FALSE(settings_unpack(blank, &t));
}

TEST(Settings, ValidRecordWithInvalidValuesIsRefused) {
  Settings s, t;
  settings_defaults(&s);
  s.joint[0].dir = 3;
  uint8_t rec[SETTINGS_RECORD];
  settings_pack(&s, rec);  // the CRC is right, the value is not
  EXPECT_FALSE(settings_unpack(rec, &t));
}

TEST(Settings, PoseRecord) {
  int16_t p[3] = {1234, -5678, 9}, q[3];
  uint8_t rec[POSE_RECORD];
  pose_pack(p, rec);
  ASSERT_TRUE(pose_unpack(rec, q));
  EXPECT_EQ(q[1], -5678);
  rec[3] ^= 1;
  EXPECT_FALSE(pose_unpack(rec, q));
}

TEST(Settings, DefaultsAreValidAndValidationNamesTheRange) {
  Settings s;
  settings_defaults(&s);
  EXPECT_EQ(validate_settings(&s).code, ERR_NONE);
  Error e = validate_limits(-100, -200, 20000);
  EXPECT_EQ(e.code, ERR_RANGE);
  EXPECT_EQ(e.field, F_MAX);
  EXPECT_EQ(e.lo, -99);
  EXPECT_EQ(validate_joint_cal(0, 0, 1000, 1500).field, F_DIR);
}

TEST(Display, FormatsStateQueueErrorAnglesAndPen) {
  char out[32];
  int32_t cmd[3] = {9000, -4549, 15000};
  display_format(out, 1, cmd, true, 27, 24, true);
  EXPECT_EQ(std::string(out, 16), "Run   Q27 E24   ");
  EXPECT_EQ(std::string(out + 16, 16), "  90  -45  150 D");
  display_format(out, 0, cmd, false, 32, 0, false);
  EXPECT_EQ(std::string(out, 16), "Off   Q32       ");
}
