#ifdef __AVR__
#include "app.h"

#include <Arduino.h>
#include <avr/sleep.h>

#include "calibration.h"
#include "config.h"
#include "display.h"
#include "feedback.h"
#include "lcd.h"
#include "lineio.h"
#include "motion.h"
#include "protocol.h"
#include "report.h"
#include "servo.h"
#include "settings.h"
#include "storage.h"
#include "uart.h"

static Settings settings;
static Motion motion;
static void sink(uint8_t b) { uart_write(b); }
static Writer writer(sink);

static LineAssembler line;
static bool line_pending;
static bool line_before_cancel;  // the pending line was received before a cancel byte
static uint8_t last_error;
static uint16_t loop_avg_us, loop_max_us;  // average (1/16 per loop) and maximum loop time
static bool reset_max;
static uint32_t busy_us, stats_from_us;  // time in loops that did work, since the last $I
static char screen[DISPLAY_COLS * DISPLAY_ROWS];
static uint32_t screen_ms;
static uint16_t lcd_us;

static void measured_now(int32_t out[ARM3R_JOINTS]) {
  for (uint8_t j = 0; j < ARM3R_JOINTS; j++) out[j] = cal_feedback_angle(&settings.joint[j], feedback_adc_x16(j));
}

static void write_outputs() {
  const int32_t *cmd = motion.commanded();
  for (uint8_t j = 0; j < ARM3R_JOINTS; j++) servo_set_ticks(j, cal_ticks(&settings.joint[j], cmd[j]));
  servo_set_ticks(SERVO_PEN, cal_ticks_us(motion.pen() ? settings.pen.down : settings.pen.up));
}

class BoardHal : public Hal {
 public:
  uint8_t rx_free() override { return uart_rx_free(); }
  void measured(int32_t out[ARM3R_JOINTS]) override { measured_now(out); }
  void servos_enable(bool on) override {
    write_outputs();
    servo_enable(on);
  }
  bool servos_enabled() override { return servo_enabled(); }
  void servos_settle() override { servo_settle(); }
  bool save_settings(const Settings &s) override { return storage_save_settings(s); }
  bool save_pose(const int16_t pose[ARM3R_JOINTS]) override { return storage_save_pose(pose); }
  void loop_stats(uint16_t *avg_us, uint16_t *max_us, uint16_t *load_permille) override {
    *avg_us = loop_avg_us;
    *max_us = loop_max_us;
    uint32_t now = micros(), span = now - stats_from_us;
    *load_permille = span ? (uint16_t)((uint64_t)busy_us * 1000 / span) : 0;
    busy_us = 0;
    stats_from_us = now;
    reset_max = true;  // the next $I reports the longest loop after this one
  }
  void last_error(uint8_t code) override { ::last_error = code; }
};

static void finish_loop(uint16_t dt, bool worked);

static BoardHal hal;
static Protocol protocol(motion, settings, hal, writer);

void app_setup() {
  uart_init();
  bool loaded = storage_load_settings(&settings);
  if (!loaded) settings_defaults(&settings);
  feedback_init();

  // Soft start: begin where the arm is measured to be, or where it was last stored.
  int32_t pose[ARM3R_JOINTS];
  measured_now(pose);
  int16_t stored[ARM3R_JOINTS];
  if (!storage_load_pose(stored)) settings_default_pose(stored);
  for (uint8_t j = 0; j < ARM3R_JOINTS; j++) {
    const JointCal &c = settings.joint[j];
    if (pose[j] < c.min - ARM3R_START_MARGIN || pose[j] > c.max + ARM3R_START_MARGIN) pose[j] = stored[j];
  }
  motion.init(pose);
  protocol.init();
  servo_init();
  write_outputs();
  servo_enable(true);

  report_banner(writer);
  report_msg(writer, loaded ? MSG_SETTINGS_LOADED : MSG_SETTINGS_DEFAULTS);
  lcd_init();
}

void app_loop() {
  uint16_t t0 = (uint16_t)micros();

  // Real-time bytes first: a stop takes effect before anything else moves.
  bool worked = false;
  uint8_t rt;
  while ((rt = uart_take_realtime()) != RT_NONE) {
    if (rt == RT_CANCEL && line_pending) line_before_cancel = true;  // waiting for a queue slot
    protocol.realtime(rt);
    worked = true;
  }

  servo_poll();
  uint8_t frames = servo_take_frames();
  if (frames) {
    worked = true;
    motion.frame((uint16_t)(frames * ARM3R_FRAME_MS), settings);
    write_outputs();
  }

  uint32_t now = millis();
  protocol.tick(now, uart_take_activity());

  if (!line_pending) {
    int16_t b;
    bool before_cancel, lost;
    while ((b = uart_read(&before_cancel, &lost)) >= 0) {  // taking a byte is cheap: not counted as work
      if (line.feed((uint8_t)b, lost)) {
        line_pending = true;
        line_before_cancel = before_cancel;  // its line end came before the cancel
        break;
      }
    }
  }
  if (line_pending && protocol.line(line.buf, line.len, line.err, line_before_cancel) == LINE_DONE) {
    line.init();
    line_pending = false;
    line_before_cancel = false;
    worked = true;
  }

  feedback_poll(now);

  if ((uint32_t)(now - screen_ms) >= 100) {
    screen_ms = now;
    display_format(screen, motion.state(), motion.commanded(), motion.pen(), motion.free_slots(), last_error,
                   servo_enabled());
    worked = true;
  }
  if ((uint16_t)((uint16_t)micros() - lcd_us) >= ARM3R_LCD_STEP_US) {
    lcd_us = (uint16_t)micros();
    worked |= lcd_step(screen);
  }

  uint16_t dt = (uint16_t)((uint16_t)micros() - t0);
  finish_loop(dt, worked);
}

// Loop statistics, then, when this loop found nothing to do, sleep (idle mode) until the next
// interrupt: a received byte, a servo frame, or Timer0's millisecond tick, so nothing waits more
// than about 1 ms. On a simulator that skips SLEEP to the next event, idle time costs nothing.
static void finish_loop(uint16_t dt, bool worked) {
  if (worked) busy_us += dt;
  if (reset_max) {
    reset_max = false;
    loop_max_us = 0;
  } else if (dt > loop_max_us) {
    loop_max_us = dt;
  }
  loop_avg_us = (uint16_t)(loop_avg_us + ((int16_t)(dt - loop_avg_us) >> 4));
  if (!worked && !line_pending) {
    set_sleep_mode(SLEEP_MODE_IDLE);
    cli();
    sleep_enable();
    sei();  // SLEEP right after SEI runs before any interrupt: none can slip in between
    sleep_cpu();
    sleep_disable();
  }
}
#endif
