/**
 * The real firmware in the loop (issue 4, section 5): the ATmega2560 build of firmware/ runs in
 * avr8js with our Mega 2560 configuration (src/virtual-arduino), the test speaks the protocol of
 * docs/protocol.md over USART0 at 115200 baud, and measures the pulse widths on the servo pins
 * to the CPU cycle. Expected pulses come from the protocol document's calibration formula,
 * computed from the document, independently of the firmware (firmware-session.ts). This
 * file: boot and soft start, calibration, limits and slew, interpolation (the link's safety is in
 * virtual-arduino-link.test.ts; two files so they run in parallel).
 */
import { beforeAll, describe, expect, it } from 'vitest';
import { buildFirmware } from '../../tools/firmware-image';
import {
  DEFAULT_CAL,
  boot as bootWith,
  expectedUs,
  settle,
  widths,
  type Cal,
} from '../../test-support/virtual-arduino/firmware-session';

let hex = '';
const boot = (options?: Parameters<typeof bootWith>[1]) => bootWith(hex, options);
beforeAll(() => {
  hex = buildFirmware();
}, 120_000);

// Simulated seconds cost wall-clock ones (about a quarter, more on a busy machine).
describe('Arm3R firmware in avr8js: servo output', { timeout: 120_000 }, () => {
  it('boots with the banner, every reply CRC-checked, and soft-starts from the measured angles', () => {
    // Servo horns at +10, -20, +5 degrees from centre at power-on (the pots read them).
    const b = boot({ startDeg: [10, -20, 5, 0] });
    expect(b.banner.text).toMatch(/^Arm3R \d+\.\d+\.\d+ proto:1 caps:\S*joints=3\S*queue=\d+\S*rx=128/);
    // The first pulse each servo ever receives is at its measured position (no jump to 1500 us);
    // the ADC resolves 180 / 819 deg = 2.2 us per count, so allow one count more than usual.
    const first = b.rig.pins.map((pin) => b.rig.pulses.history(pin)[0]!.widthUs);
    const want = [1600, 1300, 1550, 1200]; // pen up: 1200 us
    first.forEach((w, i) => expect(Math.abs(w - want[i]!)).toBeLessThanOrEqual(4.5));
    for (const pin of b.rig.pins) {
      const h = b.rig.pulses.history(pin);
      for (const p of h.slice(1)) expect(Math.abs(p.periodUs! - 20_000)).toBeLessThanOrEqual(1);
    }
    expect(b.host.badCrc).toBe(0);
    const s = b.host.status();
    expect(s.state).toBe('Idle');
    // Feedback in status: the servo angles the pots read, as joint angles (0.01 deg).
    expect(Math.abs(s.feedback[0]! - 10000)).toBeLessThanOrEqual(40);
    expect(Math.abs(s.feedback[1]! - -7000)).toBeLessThanOrEqual(40);
    expect(Math.abs(s.feedback[2]! - 9500)).toBeLessThanOrEqual(40);
  });

  it('drives each commanded angle to its calibrated pulse within +-2 us, in 0.01 degree steps', () => {
    const b = boot();
    const poses = [
      [9005, -9005, 9010], // 0.05 degrees: half-microsecond steps on the pulse
      [4500, -3000, 12000],
      [0, -12000, 15000], // the ends of the joint limits
      [3000, -6000, 6000],
    ];
    for (const q of poses) {
      expect(b.host.command(`M ${q.join(' ')} 20000`).reply.text).toMatch(/^ok/);
      const want = q.map((t, j) => expectedUs(t, DEFAULT_CAL[j]!));
      settle(b, [...want, 1200], 2500);
      widths(b)
        .slice(0, 3)
        .forEach((w, j) =>
          expect([q.join(' '), j, Math.abs(w - want[j]!) <= 2]).toEqual([q.join(' '), j, true]),
        );
    }
    // A calibration of our own: reversed joint 1, 11 us/deg, centre 1520 us, a correction table.
    b.host.waitFor(() => b.host.status().state === 'Idle', 3000);
    const cal: Cal = { offset: 9000, dir: -1, uspd: 1100, center: 1520, table: [-20, -10, 0, 5, 10, 0, -5] };
    b.host.ok(`$C 1 ${cal.offset} ${cal.dir} ${cal.uspd} ${cal.center}`);
    b.host.ok(`$T 1 ${cal.table.join(' ')}`);
    for (const t of [12345, 9000, 6000]) {
      b.host.ok(`M ${t} 0 0 20000`);
      const want = expectedUs(t, cal);
      settle(b, [want, null, null, null], 2500);
      expect([t, Math.abs(widths(b)[0]! - want) <= 2]).toEqual([t, true]);
    }
  });

  it('rejects targets outside the joint limits (nothing moves) and clamps the slew rate', () => {
    const b = boot();
    settle(b, [1500, 1500, 1500, 1200], 500);
    const before = widths(b);
    expect(b.host.command('M 30000 0 0').reply.text).toMatch(
      /^error:24 N\d+ joint 1 angle 30000 outside 0\.\.18000/,
    );
    expect(b.host.command('S 9000 500 9000 0').reply.text).toMatch(
      /^error:24 N\d+ joint 2 angle 500 outside -12000\.\.0/,
    );
    b.host.ok('$L 1 4500 13500 20000');
    expect(b.host.command('M 4000 -9000 9000').reply.text).toMatch(
      /^error:24 N\d+ joint 1 angle 4000 outside 4500\.\.13500/,
    );
    b.rig.vm.runMs(100);
    // Unchanged (edges are timed to the instruction that ends on them: +-0.25 us of jitter).
    widths(b).forEach((w, i) => expect(Math.abs(w - before[i]!)).toBeLessThanOrEqual(0.5));
    // A 40-degree jump asked for in 1 ms: the firmware ramps at vmax = 200 deg/s, 4 deg (40 us)
    // per 20 ms frame, and arrives.
    b.rig.pulses.clear();
    b.host.ok('S 13000 -9000 9000 0 1');
    settle(b, [expectedUs(13000, DEFAULT_CAL[0]!), 1500, 1500, 1200], 1000);
    const h = b.rig.pulses.history(11).map((p) => p.widthUs);
    const steps = h.slice(1).map((w, i) => w - h[i]!);
    expect(Math.max(...steps)).toBeLessThanOrEqual(40.5);
    expect(steps.filter((s) => s > 1).length).toBeGreaterThanOrEqual(9); // 400 us in >= 10 frames
  });

  it('servos off means no pulse at all, and on starts with a whole pulse (no runt either way)', () => {
    const b = boot();
    const want = [1500, 1500, 1500, 1200];
    settle(b, want, 500);
    // Switch at many phases of the 20 ms frame (the commands arrive when the host sends them).
    for (let k = 0; k < 6; k++) {
      b.rig.pulses.clear();
      expect(b.host.command('$E 0').reply.text).toMatch(/^ok/);
      b.rig.vm.runMs(60 + 3.3 * k);
      for (const pin of b.rig.pins) {
        const h = b.rig.pulses.history(pin);
        // At most the pulse already under way when the command was taken, and only whole.
        expect(h.length, `pin ${pin}: pulses after $E 0`).toBeLessThanOrEqual(2);
        for (const p of h)
          expect(p.widthUs, `pin ${pin}`).toBeGreaterThanOrEqual(want[b.rig.pins.indexOf(pin)]! - 1);
        expect(b.rig.pulses.current(pin, 25_000)).toBeNull();
      }
      b.rig.pulses.clear();
      expect(b.host.command('$E 1').reply.text).toMatch(/^ok/);
      b.rig.vm.runMs(50 + 2.9 * k);
      b.rig.pins.forEach((pin, i) => {
        const h = b.rig.pulses.history(pin);
        expect(h.length, `pin ${pin}: pulses after $E 1`).toBeGreaterThanOrEqual(2);
        // The first pulse is whole: the soft start's measured angle, within one ADC count (2.2 us)
        // of the commanded one. (avr8js does not keep a disconnected output's state, so the late
        // start real hardware showed is checked against the datasheet's model in servo_test.cpp.)
        expect(Math.abs(h[0]!.widthUs - want[i]!), `pin ${pin} first pulse`).toBeLessThanOrEqual(4.5);
      });
    }
  });

  it('interpolates a timed setpoint linearly, frame by frame, and on time', () => {
    const b = boot();
    settle(b, [1500, 1500, 1500, 1200], 500);
    b.rig.pulses.clear();
    // From (90, -90, 90) to (110, -70, 100) over 400 ms: 20 frames of +10, -10, +5 us.
    b.host.ok('S 9000 -9000 9000 0 20');
    const okAt = b.host.command('S 11000 -7000 10000 0 400').reply.cycle;
    b.rig.vm.runMs(600);
    const series = [11, 12, 5].map((pin) => b.rig.pulses.history(pin));
    const j1 = series[0]!;
    const moving = j1.filter((p) => p.widthUs > 1500.5 && p.widthUs < 1699.5);
    expect(moving.length).toBeGreaterThanOrEqual(18);
    expect(moving.length).toBeLessThanOrEqual(20);
    // Every frame steps by 10 us (the linear interpolation, on the 0.5 us grid).
    const w = j1.map((p) => p.widthUs);
    const first = w.findIndex((x) => x > 1500.5);
    for (let i = first; i < first + 19; i++) expect(Math.abs(w[i + 1]! - w[i]! - 10)).toBeLessThanOrEqual(1);
    // All three joints move together: at every frame their fractions of the way agree.
    series[0]!.forEach((p, i) => {
      if (p.widthUs <= 1500.5 || p.widthUs >= 1699.5) return;
      const f1 = (p.widthUs - 1500) / 200;
      const f2 = (1500 - series[1]![i]!.widthUs) / 200;
      const f3 = (series[2]![i]!.widthUs - 1500) / 100;
      expect(Math.abs(f1 - f2)).toBeLessThanOrEqual(0.005);
      expect(Math.abs(f1 - f3)).toBeLessThanOrEqual(0.01);
    });
    // On time: the ramp starts after the 20 ms lead-in setpoint, within the frame that computes
    // it and the frame whose pulse carries it (the timer takes a new OCR at the frame boundary),
    // and lasts 400 ms (+- one frame).
    const startMs = (moving[0]!.riseCycle - okAt) / 16_000;
    expect(startMs).toBeGreaterThanOrEqual(0);
    expect(startMs).toBeLessThanOrEqual(60.5);
    const arrived = j1.find((p) => p.widthUs >= 1699.5)!;
    const rampMs = (arrived.riseCycle - moving[0]!.riseCycle) / 16_000;
    expect(Math.abs(rampMs - 400)).toBeLessThanOrEqual(20.5);
  });
});
