// The servo outputs' switching rule (servo_timing.h) against a model of the ATmega2560's compare
// output unit in fast PWM mode 14, as the datasheet describes it: while the output is connected,
// its OCnx state is set at BOTTOM and cleared on the compare match (count OCR); disconnected, the
// pin shows the port (low) and OCnx keeps its state; connecting shows OCnx on the pin at once.
#include <gtest/gtest.h>

#include <vector>

#include "servo_timing.h"

namespace {

struct Output {
  bool connected = false;
  bool ocnx = false;  // the internal output compare state
  bool pin() const { return connected && ocnx; }
};

// Runs the counter for `periods` from count 0 and switches the output to `on` at the first count
// >= `request` (counted from the start) that `when` allows. Returns the widths, in counts, of the
// high runs on the pin that began at or after the request (one under way at the end not counted).
template <typename When>
std::vector<int> pulses(Output out, uint16_t ocr, long request, bool on, When when, int periods = 4) {
  std::vector<int> widths;
  int run = -1;  // counts high so far, -1 when low
  long began = 0;
  bool switched = false;
  for (long t = 0; t < (long)periods * (SERVO_TOP + 1); t++) {
    uint16_t c = (uint16_t)(t % (SERVO_TOP + 1));
    // The timer acts at this count (BOTTOM sets, the match clears), then the CPU may switch.
    if (out.connected && c == 0) out.ocnx = true;
    if (out.connected && c == ocr + 1) out.ocnx = false;  // high for counts 0..OCR: OCR + 1 counts
    if (!switched && t >= request && when(c)) {
      out.connected = on;
      switched = true;
    }
    if (out.pin()) {
      if (run < 0) began = t;
      run = run < 0 ? 1 : run + 1;
    } else if (run >= 0) {
      if (began >= request) widths.push_back(run);
      run = -1;
    }
  }
  return widths;
}

// The old rule: switch in the overflow interrupt, which runs a few counts after BOTTOM.
bool in_overflow_handler(uint16_t c) { return c == 4; }

Output running() {
  Output o;
  o.connected = true;
  o.ocnx = false;
  return o;
}

Output off_after(bool (*when)(uint16_t), uint16_t ocr) {
  // An output that was switched off under `when`: its OCnx state as the disconnection left it.
  Output o = running();
  for (uint16_t c = 0; !when(c); c++) {
    if (c == 0) o.ocnx = true;
    if (c == ocr + 1) o.ocnx = false;
  }
  o.connected = false;
  return o;
}

}  // namespace

TEST(ServoSwitch, TheWindowLiesBetweenTheLongestPulseAndTop) {
  EXPECT_EQ(SERVO_MAX_TICKS, 5000u);  // 2500 us, the firmware's absolute pulse clamp
  EXPECT_FALSE(servo_can_switch(0));
  EXPECT_FALSE(servo_can_switch(SERVO_MAX_TICKS + 1));  // the longest pulse has only just ended
  EXPECT_TRUE(servo_can_switch(SERVO_SWITCH_FROM));
  EXPECT_TRUE(servo_can_switch(SERVO_SWITCH_UNTIL));
  EXPECT_FALSE(servo_can_switch(SERVO_TOP));
  // Most of the period: a main loop pass (1.7 ms at most, firmware/README.md) always finds it.
  EXPECT_GE((SERVO_SWITCH_UNTIL - SERVO_SWITCH_FROM) / 2, 17000u);  // us
}

TEST(ServoSwitch, OffMeansNoPulseAfterTheSwitchAndNoRunt) {
  for (uint16_t ocr : std::vector<uint16_t>{1000, 3000, SERVO_MAX_TICKS}) {
    for (long request = 0; request <= (long)SERVO_TOP; request += 1021) {
      std::vector<int> w = pulses(running(), ocr, request, false, servo_can_switch);
      // At most one pulse after the request (before the window opens), and whole.
      EXPECT_LE(w.size(), 1u) << "ocr " << ocr << " request at " << request;
      for (int x : w) EXPECT_EQ(x, ocr + 1) << "ocr " << ocr << " request at " << request;
    }
  }
}

TEST(ServoSwitch, OnStartsWithAWholePulse) {
  for (uint16_t ocr : std::vector<uint16_t>{1000, 3000, SERVO_MAX_TICKS}) {
    for (long request = 0; request <= (long)SERVO_TOP; request += 1021) {
      Output off = off_after(servo_can_switch, ocr);
      std::vector<int> w = pulses(off, ocr, request, true, servo_can_switch);
      ASSERT_GE(w.size(), 2u);
      for (int x : w) EXPECT_EQ(x, ocr + 1) << "ocr " << ocr << " request at " << request;
    }
  }
}

TEST(ServoSwitch, TheModelShowsTheOldRulesRuntAndShortFirstPulse) {
  // What an independent simulator measured on the old firmware: switching at the overflow
  // interrupt leaves a runt on off (a few counts; about 2 us with the handler's own latency) and
  // a first pulse short by as much on on. The model must see both, or the tests above prove nothing.
  std::vector<int> w = pulses(running(), 3000, 0, false, in_overflow_handler);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0], 4);  // counts 0..3 high, then disconnected: a runt
  w = pulses(off_after(in_overflow_handler, 3000), 3000, 0, true, in_overflow_handler);
  ASSERT_GE(w.size(), 2u);
  EXPECT_EQ(w[0], 3001 - 4);  // the first pulse began late, at the switch
  EXPECT_EQ(w[1], 3001);
}
