// Motion and protocol behaviour: the queue, interpolation on time, clamps, hold/stop, watchdog,
// flow control and sequencing.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "crc16.h"
#include "motion.h"
#include "session.h"

static Settings defaults() {
  Settings s;
  settings_defaults(&s);
  return s;
}

static Setpoint sp(int16_t a, int16_t b, int16_t c, uint16_t ms, uint8_t flags = SP_STREAM) {
  Setpoint p;
  p.a[0] = a;
  p.a[1] = b;
  p.a[2] = c;
  p.ms = ms;
  p.flags = flags;
  return p;
}

TEST(Motion, InterpolatesLinearlyOnTime) {
  Settings s = defaults();
  Motion m;
  int32_t start[3] = {9000, -9000, 9000};
  m.init(start);
  ASSERT_TRUE(m.push(sp(10000, -9500, 9000, 200)));  // 10 frames
  for (int f = 1; f <= 10; f++) {
    m.frame(ARM3R_FRAME_MS, s);
    EXPECT_NEAR(m.commanded()[0], 9000 + 1000 * f / 10, 1) << "frame " << f;
    EXPECT_NEAR(m.commanded()[1], -9000 - 500 * f / 10, 1) << "frame " << f;
  }
  EXPECT_EQ(m.commanded()[0], 10000);
  EXPECT_TRUE(m.idle());
  EXPECT_FALSE(m.streaming());
}

TEST(Motion, SetpointsShorterThanAFrameAreSampledInOrder) {
  Settings s = defaults();
  Motion m;
  int32_t start[3] = {9000, -9000, 9000};
  m.init(start);
  for (int i = 1; i <= 10; i++) ASSERT_TRUE(m.push(sp((int16_t)(9000 + 10 * i), -9000, 9000, 10)));
  // Each 20 ms frame passes two 10 ms setpoints.
  for (int f = 1; f <= 5; f++) {
    m.frame(ARM3R_FRAME_MS, s);
    EXPECT_EQ(m.commanded()[0], 9000 + 20 * f);
  }
  EXPECT_EQ(m.free_slots(), ARM3R_QUEUE);
}

TEST(Motion, SlewRateIsClampedWhateverIsQueued) {
  Settings s = defaults();  // vmax 20000 (0.01 deg/s): 400 per 20 ms frame
  Motion m;
  int32_t start[3] = {0, -9000, 9000};
  m.init(start);
  m.push(sp(18000, -9000, 9000, 1));  // 180 degrees in 1 ms
  int32_t prev = 0;
  for (int f = 0; f < 50; f++) {
    m.frame(ARM3R_FRAME_MS, s);
    EXPECT_LE(m.commanded()[0] - prev, 400);
    prev = m.commanded()[0];
  }
  EXPECT_EQ(m.commanded()[0], 18000);  // 45 frames, then holds
}

TEST(Motion, LimitsClampTheTargetAndAStartOutsideRampsIn) {
  Settings s = defaults();
  s.joint[0].max = 10000;  // limits narrowed after a target was queued
  Motion m;
  int32_t start[3] = {9000, 500, 9000};  // joint 2 measured 5 degrees beyond its max of 0
  m.init(start);
  m.push(sp(12000, -9000, 9000, 100));
  for (int f = 0; f < 40; f++) {
    m.frame(ARM3R_FRAME_MS, s);
    EXPECT_LE(m.commanded()[0], 10000);
    if (f == 0) {
      EXPECT_EQ(m.commanded()[1], 100);  // one slew step (400) toward the limit, no jump
    }
  }
  EXPECT_EQ(m.commanded()[0], 10000);
  EXPECT_EQ(m.commanded()[1], -9000);
}

TEST(Motion, HoldFreezesTheClockAndStopDropsTheQueue) {
  Settings s = defaults();
  Motion m;
  int32_t start[3] = {9000, -9000, 9000};
  m.init(start);
  m.push(sp(10000, -9000, 9000, 200));
  m.push(sp(11000, -9000, 9000, 200));
  m.frame(ARM3R_FRAME_MS, s);
  int32_t held = m.commanded()[0];
  m.hold();
  for (int f = 0; f < 10; f++) m.frame(ARM3R_FRAME_MS, s);
  EXPECT_EQ(m.commanded()[0], held);
  EXPECT_EQ(m.state(), MS_HOLD);
  m.resume();
  m.frame(ARM3R_FRAME_MS, s);
  EXPECT_EQ(m.commanded()[0], held + 100);
  m.stop();
  EXPECT_EQ(m.free_slots(), ARM3R_QUEUE);
  EXPECT_FALSE(m.streaming());
  int32_t at = m.commanded()[0];
  for (int f = 0; f < 10; f++) m.frame(ARM3R_FRAME_MS, s);
  EXPECT_EQ(m.commanded()[0], at);
  EXPECT_EQ(m.state(), MS_STOP);
  m.clear();
  for (int f = 0; f < 10; f++) m.frame(ARM3R_FRAME_MS, s);
  EXPECT_EQ(m.commanded()[0], at);  // cleared: holds where it stopped, does not resume the stream
  EXPECT_EQ(m.state(), MS_IDLE);
}

TEST(Motion, CancelDropsTheQueueHoldsWhereItIsAndLatchesNothing) {
  Settings s = defaults();
  Motion m;
  int32_t start[3] = {9000, -9000, 9000};
  m.init(start);
  // A fast segment: the command lags the interpolated target (slew clamp, 200 deg/s = 400 per
  // frame), so "where it is" is the command, not the target.
  m.push(sp(15000, -9000, 9000, 40));
  m.push(sp(16000, -9000, 9000, 200));
  m.frame(ARM3R_FRAME_MS, s);
  int32_t at = m.commanded()[0];
  EXPECT_EQ(at, 9400);
  EXPECT_EQ(m.state(), MS_RUN);
  EXPECT_TRUE(m.cancel());
  EXPECT_EQ(m.free_slots(), ARM3R_QUEUE);
  EXPECT_FALSE(m.streaming());  // the watchdog is disarmed
  EXPECT_EQ(m.state(), MS_IDLE);  // not Stop: nothing to clear
  EXPECT_TRUE(m.idle());
  for (int f = 0; f < 10; f++) m.frame(ARM3R_FRAME_MS, s);
  EXPECT_EQ(m.commanded()[0], at);  // no jump toward the dropped targets, no drift
  EXPECT_EQ(m.last_target()[0], at);
  // The next move starts from there, at the slew limit.
  m.push(sp(9000, -9000, 9000, 20));
  m.frame(ARM3R_FRAME_MS, s);
  EXPECT_EQ(m.commanded()[0], 9000);
  EXPECT_EQ(m.state(), MS_IDLE);
}

TEST(Motion, CancelLeavesFeedHoldButNotAStopOrAnAlarm) {
  Settings s = defaults();
  Motion m;
  int32_t start[3] = {9000, -9000, 9000};
  m.init(start);
  m.push(sp(10000, -9000, 9000, 200));
  m.frame(ARM3R_FRAME_MS, s);
  m.hold();
  EXPECT_TRUE(m.cancel());
  EXPECT_FALSE(m.held());
  EXPECT_EQ(m.state(), MS_IDLE);
  m.push(sp(10000, -9000, 9000, 200));
  m.stop();
  EXPECT_FALSE(m.cancel());
  EXPECT_EQ(m.state(), MS_STOP);  // still latched: only $X clears it
  m.clear();
  m.alarm(ALARM_HOST_SILENT);
  EXPECT_FALSE(m.cancel());
  EXPECT_EQ(m.state(), MS_ALARM);
}

TEST(Motion, PenIsSetAsItsSegmentBegins) {
  Settings s = defaults();
  Motion m;
  int32_t start[3] = {9000, -9000, 9000};
  m.init(start);
  m.push(sp(9000, -9000, 9000, 250, SP_PEN));
  EXPECT_FALSE(m.pen());
  m.frame(ARM3R_FRAME_MS, s);
  EXPECT_TRUE(m.pen());
}

TEST(Motion, QueueRefusesWhenFull) {
  Motion m;
  int32_t start[3] = {9000, -9000, 9000};
  m.init(start);
  for (int i = 0; i < ARM3R_QUEUE; i++) ASSERT_TRUE(m.push(sp(9000, -9000, 9000, 20)));
  EXPECT_FALSE(m.push(sp(9000, -9000, 9000, 20)));
  EXPECT_EQ(m.free_slots(), 0);
}

static std::string framed(uint32_t n, const std::string &body) {
  std::string head = "N" + std::to_string(n) + " " + body;
  char hex[6];
  snprintf(hex, sizeof hex, "*%04X", crc16(head.data(), head.size()));
  return head + hex;
}

TEST(Protocol, FullQueueDelaysTheOkInsteadOfOverrunning) {
  Rig rig;
  rig.send(framed(0, "$P 100"));
  for (uint32_t i = 1; i <= ARM3R_QUEUE; i++) rig.send(framed(i, "S 9000 -9000 9000 0"));
  auto out = rig.take_output();
  ASSERT_EQ(out.size(), (size_t)ARM3R_QUEUE + 1);
  EXPECT_EQ(out.back().substr(0, out.back().find('*')), "ok N32 Q0 R128");
  rig.send(framed(ARM3R_QUEUE + 1, "S 9000 -9000 9000 0"));
  EXPECT_TRUE(rig.take_output().empty());  // waiting: no reply yet, nothing dropped
  EXPECT_TRUE(rig.pending);
  rig.frames(5);  // 100 ms: one setpoint done, a slot frees
  out = rig.take_output();
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].substr(0, out[0].find('*')), "ok N33 Q0 R128");
  rig.realtime('^');  // a stop while a line waits: the line is answered, not executed
  rig.send(framed(34, "S 9000 -9000 9000 0"));
  out = rig.take_output();
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[1].substr(0, out[1].find('*')), "error:25 N34 stopped, send $X to clear");
}

TEST(Protocol, CancelAnswersWithAStatusAndRefusesTheLineThatWaitedBeforeIt) {
  Rig rig;
  rig.send(framed(0, "$P 100"));
  for (uint32_t i = 1; i <= ARM3R_QUEUE; i++) rig.send(framed(i, "S 10000 -9000 9000 0"));
  rig.frames(1);  // the first setpoint begins: its slot frees
  rig.send(framed(ARM3R_QUEUE + 1, "S 10000 -9000 9000 0"));
  rig.send(framed(ARM3R_QUEUE + 2, "S 11000 -9000 9000 0"));  // waits for a slot
  rig.frames(2);
  EXPECT_TRUE(rig.pending);
  EXPECT_EQ(rig.take_output().size(), (size_t)ARM3R_QUEUE + 2);  // N0..N33 answered
  rig.realtime(0x18);
  auto out = rig.take_output();
  // The line that waited was sent before the cancel: answered (the sequence moves on), not queued.
  ASSERT_EQ(out.size(), 3u) << (out.size() ? out[0] : "") << " / " << (out.size() > 1 ? out[1] : "");
  EXPECT_EQ(out[0].substr(0, out[0].find('*')), "[MSG:cancelled]");
  EXPECT_EQ(out[1].substr(0, out[1].find('|')), "<Idle");
  EXPECT_NE(out[1].find("|Q:32|"), std::string::npos);
  EXPECT_EQ(out[2].substr(0, out[2].find('*')), "error:30 N34 cancelled, not queued");
  EXPECT_FALSE(rig.pending);
  int32_t at = rig.motion.commanded()[0];
  rig.frames(10);
  EXPECT_EQ(rig.motion.commanded()[0], at);
  // Not latched: the next line moves without $X.
  rig.send(framed(35, "M 9000 -9000 9000"));
  out = rig.take_output();
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].substr(0, out[0].find('*')), "ok N35 Q31 R128");
  rig.frames(1);
  EXPECT_NE(rig.motion.commanded()[0], at);
  // A cancel does not clear a stop: only the status answers it.
  rig.realtime('^');
  rig.take_output();
  rig.realtime(0x18);
  out = rig.take_output();
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].substr(0, out[0].find('|')), "<Stop");
}

TEST(Protocol, N0RestartsTheSequenceAndDuplicatesAreNotExecuted) {
  Rig rig;
  rig.send(framed(0, "$P 100"));
  rig.send(framed(1, "S 10000 -9000 9000 0"));
  rig.send(framed(1, "S 10000 -9000 9000 0"));  // resent after a lost ok
  EXPECT_EQ(rig.motion.free_slots(), ARM3R_QUEUE - 1);
  rig.send(framed(0, "$P 100"));  // a new session
  rig.send(framed(1, "S 10000 -9000 9000 0"));
  EXPECT_EQ(rig.motion.free_slots(), ARM3R_QUEUE - 2);
  EXPECT_EQ(rig.protocol.next_line(), 2u);
}

TEST(Protocol, WatchdogIsArmedByStreamsOnly) {
  Rig rig;
  rig.send("M 12000 -9000 9000 1000");  // 3 s move typed by a person
  rig.take_output();
  rig.frames(200);  // 4 s without a byte
  EXPECT_EQ(rig.motion.alarm_code(), ALARM_NONE);
  EXPECT_EQ(rig.motion.commanded()[0], 12000);
  rig.send("S 12000 -9000 9000 0 3000");
  rig.frames(49);
  EXPECT_EQ(rig.motion.alarm_code(), ALARM_NONE);
  rig.realtime('?');  // a status poll keeps it alive
  rig.frames(49);
  EXPECT_EQ(rig.motion.alarm_code(), ALARM_NONE);
  rig.frames(1);
  EXPECT_EQ(rig.motion.alarm_code(), ALARM_HOST_SILENT);
  EXPECT_EQ(rig.motion.free_slots(), ARM3R_QUEUE);
}

TEST(Protocol, WatchdogAlarmChangesNoPulseAfterItsLine) {
  // docs/protocol.md 3.5: after ALARM:1 the arm holds. The board's main loop computes a servo
  // frame in the 3 ms before its pulse, writes it to the double-buffered compare registers (they
  // load when the pulse begins: bottom()), and checks the watchdog in the same pass. An alarm
  // reported between the write and the pulse let that pulse change after the ALARM line.
  Rig rig;
  rig.send("S 12000 -9000 9000 0 3000");  // 10 deg/s: joint 1 moves 0.2 deg every frame
  rig.take_output();
  bool alarmed = false;
  int32_t at_alarm[ARM3R_JOINTS] = {0, 0, 0};
  int32_t first_pin = 0;
  for (int i = 0; i < 80 && !alarmed; i++) {
    rig.now += ARM3R_FRAME_MS;
    rig.motion.frame(ARM3R_FRAME_MS, rig.settings);
    rig.hal.write(rig.motion.commanded());
    rig.protocol.tick(rig.now, false);  // the same pass of the loop, before the pulse begins
    for (const std::string &l : rig.take_output())
      if (l.rfind("ALARM:1 ", 0) == 0) {
        alarmed = true;
        for (int j = 0; j < ARM3R_JOINTS; j++) at_alarm[j] = rig.hal.pins[j];  // as the line is written
      }
    rig.hal.bottom();
    if (i == 0) first_pin = rig.hal.pins[0];
  }
  ASSERT_TRUE(alarmed);
  EXPECT_GT(at_alarm[0], first_pin + 900);  // it was moving until then
  for (int i = 0; i < 10; i++) {
    rig.now += ARM3R_FRAME_MS;
    rig.motion.frame(ARM3R_FRAME_MS, rig.settings);
    rig.hal.write(rig.motion.commanded());
    rig.protocol.tick(rig.now, false);
    rig.hal.bottom();
    for (int j = 0; j < ARM3R_JOINTS; j++) EXPECT_EQ(rig.hal.pins[j], at_alarm[j]) << "joint " << j + 1;
  }
  // What the status reports is what the servos get.
  for (int j = 0; j < ARM3R_JOINTS; j++) EXPECT_EQ(rig.motion.commanded()[j], at_alarm[j]);
}

TEST(Protocol, WatchdogStaysArmedInFeedHold) {
  // docs/protocol.md 7: a held stream still has setpoints queued, so a host keeps polling.
  Rig rig;
  rig.send("S 12000 -9000 9000 0 3000");
  rig.realtime('!');
  rig.frames(49);  // 0.98 s, the last byte was the hold
  EXPECT_EQ(rig.motion.alarm_code(), ALARM_NONE);
  rig.realtime('?');
  rig.frames(49);
  EXPECT_EQ(rig.motion.alarm_code(), ALARM_NONE);
  rig.frames(1);  // 1 s after the poll
  EXPECT_EQ(rig.motion.alarm_code(), ALARM_HOST_SILENT);
}

TEST(Protocol, SaveWritesSettingsAndPose) {
  Rig rig;
  rig.send("$L 1 100 17000 30000");
  rig.send("$S");
  EXPECT_EQ(rig.hal.settings_saves, 1);
  EXPECT_EQ(rig.hal.saved.joint[0].min, 100);
  EXPECT_EQ(rig.hal.saved_pose[0], 9000);
  rig.hal.save_ok = false;
  rig.take_output();
  rig.send("$S");
  auto out = rig.take_output();
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].substr(0, out[0].find('*')), "error:29 EEPROM write failed");
}

TEST(Protocol, LimitsThatWouldLeaveTheArmOutsideAreRefused) {
  Rig rig;  // joint 2 is commanded at -90 deg
  rig.take_output();
  rig.send("$L 2 1 102 8921");
  auto out = rig.take_output();
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].substr(0, out[0].find('*')), "error:24 joint 2 angle -9000 outside 1..102");
  EXPECT_EQ(rig.settings.joint[1].min, -12000);
  EXPECT_EQ(rig.settings.joint[1].max, 0);
  // Limits that hold the arm are taken.
  rig.send("$L 2 -12000 9000 20000");
  out = rig.take_output();
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].substr(0, 2), "ok");
  EXPECT_EQ(rig.settings.joint[1].max, 9000);
}

TEST(Protocol, RestoringDefaultsThatWouldLeaveTheArmOutsideIsRefused) {
  Rig rig;
  rig.send("$L 2 -12000 9000 20000");
  rig.send("M 9000 5000 9000 6000");
  rig.frames(200);
  ASSERT_EQ(rig.motion.commanded()[1], 5000);
  rig.take_output();
  rig.send("$R");
  auto out = rig.take_output();
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].substr(0, out[0].find('*')), "error:24 joint 2 angle 5000 outside -12000..0");
  EXPECT_EQ(rig.settings.joint[1].max, 9000);  // nothing restored
  // Back inside the defaults' limits, $R restores them.
  rig.send("M 9000 -1000 9000 6000");
  rig.frames(200);
  rig.take_output();
  rig.send("$R");
  out = rig.take_output();
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].substr(0, out[0].find('*')), "[MSG:defaults restored (not saved)]");
  EXPECT_EQ(rig.settings.joint[1].max, 0);
}

TEST(Protocol, MoveDurationFollowsTheSlowestJointDistance) {
  Rig rig;
  rig.send("M 9000 -6000 12000 2000");  // 30 deg at 20 deg/s: 1.5 s = 75 frames
  rig.frames(37);
  EXPECT_NEAR(rig.motion.commanded()[1], -9000 + 3000 * 740 / 1500, 2);
  EXPECT_NEAR(rig.motion.commanded()[2], 9000 + 3000 * 740 / 1500, 2);
  rig.frames(38);
  EXPECT_EQ(rig.motion.commanded()[1], -6000);
  EXPECT_TRUE(rig.motion.idle());
}
