/**
 * The real firmware in the loop (issue 4, section 5): the ATmega2560 build of firmware/ runs in
 * avr8js with our Mega 2560 configuration (src/virtual-arduino), the test speaks the protocol of
 * docs/protocol.md over USART0 at 115200 baud, and measures the pulse widths on the servo pins
 * to the CPU cycle. Expected pulses come from the protocol document's calibration formula,
 * computed from the document, independently of the firmware (firmware-session.ts). This
 * file: the watchdog, status polling and e-stop, and the sustained setpoint rate.
 */
import { beforeAll, describe, expect, it } from 'vitest';
import { parseStatus } from '../../test-support/virtual-arduino/firmware-host';
import { buildFirmware } from '../../tools/firmware-image';
import {
  DEFAULT_CAL,
  boot as bootWith,
  expectedUs,
  settle,
  widths,
} from '../../test-support/virtual-arduino/firmware-session';

let hex = '';
const boot = (options?: Parameters<typeof bootWith>[1]) => bootWith(hex, options);
beforeAll(() => {
  hex = buildFirmware();
}, 120_000);

// Simulated seconds cost wall-clock ones (about a quarter, more on a busy machine).
describe('Arm3R firmware in avr8js: the link', { timeout: 120_000 }, () => {
  it('holds position and latches ALARM:1 when the host goes silent mid-stream, and clears with $X', () => {
    const b = boot();
    settle(b, [1500, 1500, 1500, 1200], 500);
    b.host.ok('S 9000 -9000 9000 0 20');
    const last = b.host.command('S 12000 -9000 9000 0 3000').reply;
    // Nothing more is sent: the host has gone silent (its last byte came just before this reply).
    const alarm = b.host.waitFor((r) => r.text.startsWith('ALARM:'), 1500);
    expect(alarm.text).toMatch(/^ALARM:1 host silent/);
    const silentMs = (alarm.cycle - last.cycle) / 16_000;
    expect(silentMs).toBeGreaterThanOrEqual(995);
    expect(silentMs).toBeLessThanOrEqual(1050);
    // Held where it was: between the start (1500) and the target (1800), and no longer moving.
    b.rig.vm.runMs(45);
    const held = widths(b)[0]!;
    expect(held).toBeGreaterThan(1550);
    expect(held).toBeLessThan(1750);
    b.rig.vm.runMs(200);
    // (Edges are timed to the instruction that ends on them: +-0.25 us of jitter.)
    expect(Math.abs(widths(b)[0]! - held)).toBeLessThanOrEqual(0.5);
    expect(b.host.command('S 9000 -9000 9000 0').reply.text).toMatch(/^error:26 /);
    expect(b.host.status()).toMatchObject({ state: 'Alarm', alarm: 1 });
    const cleared = b.host.command('$X');
    expect(cleared.reply.text).toMatch(/^ok/);
    expect(cleared.data.map((r) => r.text)).toContain('[MSG:cleared]');
    expect(b.host.status()).toMatchObject({ state: 'Idle', alarm: 0 });
    expect(Math.abs(widths(b)[0]! - held)).toBeLessThanOrEqual(0.5);
  });

  it('changes no servo pulse from the first byte of the ALARM line on (issue 16)', () => {
    // The watchdog expires in the last 3 ms before a pulse, after that pulse's frame was written
    // to the (double-buffered) compare registers: the firmware once reported the alarm there and
    // the pulse still changed, by a whole frame's step, after the ALARM line had begun.
    const b = boot();
    settle(b, [1500, 1500, 1500, 1200], 500);
    const vm = b.rig.vm;
    b.host.ok('S 9000 -9000 9000 0 20');
    b.host.ok('S 12000 -9000 9000 0 3000'); // 10 deg/s: joint 1's pulse grows 2 us a frame
    vm.runMs(100);
    const frame = 20 * 16_000;
    const rise0 = b.rig.pulses.last(11)!.riseCycle; // a pulse begins: the frame grid
    const charCycles = (10 * 16e6) / vm.serial.firmwareBaud;
    // The host's last byte (an empty line, ignored) arrives 19 ms into a frame, so the 1000 ms
    // of silence (50 frames) end 19 ms into one too: in the 3 ms before the next pulse.
    vm.runCycles(rise0 + 5 * frame + 19 * 16_000 - charCycles - vm.cycles);
    b.host.raw('\n');
    const silentFrom = vm.cycles + (10 * 16e6) / 115200;
    let text = '';
    let first = 0;
    let alarmAt: number | null = null;
    const off = vm.serial.onByte((byte, cycle) => {
      if (text === '') first = cycle - charCycles; // its start bit: the byte is on the wire
      if (byte !== 10) text += String.fromCharCode(byte);
      else {
        if (text.startsWith('ALARM:1 ') && alarmAt === null) alarmAt = first;
        text = '';
      }
    });
    vm.runUntil(() => alarmAt !== null, 1100);
    vm.runMs(250);
    off();
    expect(alarmAt).not.toBeNull();
    const expiry = silentFrom + 1000 * 16_000;
    expect((((expiry - rise0) % frame) + frame) % frame).toBeGreaterThanOrEqual(17 * 16_000);
    for (const pin of b.rig.pins) {
      const h = b.rig.pulses.history(pin);
      const on = h.filter((p) => p.riseCycle <= alarmAt!).at(-1)!; // the pulse given at the line
      const after = h.filter((p) => p.riseCycle > alarmAt!);
      expect(after.length).toBeGreaterThanOrEqual(10);
      for (const p of after) expect(Math.abs(p.widthUs - on.widthUs), `pin ${pin}`).toBeLessThanOrEqual(0.5);
    }
    // Joint 1 was moving until then (2 us a frame), so a frame's step would have shown.
    const j1 = b.rig.pulses.history(11).filter((p) => p.riseCycle <= alarmAt!);
    expect(j1.at(-1)!.widthUs - j1.at(-3)!.widthUs).toBeGreaterThanOrEqual(3);
  });

  it('keeps streaming while the host polls status, and stops within one frame on ^', () => {
    const b = boot();
    settle(b, [1500, 1500, 1500, 1200], 500);
    b.host.ok('S 9000 -9000 9000 0 20');
    b.host.ok('S 13000 -9000 9000 0 1600');
    // Polls at 4 Hz keep the watchdog fed through a 1.6-second segment.
    for (let i = 0; i < 5; i++) {
      b.rig.vm.runMs(250);
      expect(b.host.status().state).toBe('Run');
    }
    expect(b.host.replies.some((r) => r.text.startsWith('ALARM:'))).toBe(false);
    // E-stop mid-move: every pulse after the next frame is the same.
    b.rig.pulses.clear();
    b.host.raw('^');
    const stopCycle = b.rig.vm.cycles + 1389; // when the byte has arrived
    b.host.waitFor((r) => r.text.startsWith('[MSG:stopped'), 100);
    b.rig.vm.runMs(200);
    const after = b.rig.pulses.history(11).filter((p) => p.riseCycle > stopCycle + 20 * 16_000);
    expect(after.length).toBeGreaterThanOrEqual(8);
    const aw = after.map((p) => p.widthUs);
    expect(Math.max(...aw) - Math.min(...aw)).toBeLessThanOrEqual(0.5);
    expect(after[0]!.widthUs).toBeLessThan(expectedUs(13000, DEFAULT_CAL[0]!) - 10);
    expect(b.host.command('S 9000 -9000 9000 0').reply.text).toMatch(/^error:25 /);
    expect(parseStatus(b.host.replies.filter((r) => r.text.startsWith('<')).at(-1)!.text)).not.toBeNull();
  });

  it('sustains >= 100 setpoints/s at 115200 baud with no line lost, rejected or overrun', () => {
    const b = boot();
    settle(b, [1500, 1500, 1500, 1200], 500);
    b.host.ok('$P 10');
    // 160 setpoints 10 ms apart (1.6 s of motion), a slow sine on joint 1.
    const lines = Array.from({ length: 160 }, (_, i) => {
      const a1 = Math.round(9000 + 1500 * Math.sin((2 * Math.PI * i) / 160));
      return `S ${a1} -9000 9000 0`;
    });
    let minQ = Infinity;
    const off = b.host.onReply((r) => {
      const m = /^ok N\d+ Q(\d+)/.exec(r.text);
      if (m) minQ = Math.min(minQ, Number(m[1]));
    });
    const res = b.host.stream(lines, 5000, 100, () => {
      // A status poll every 250 ms, as the page does.
      if (b.rig.vm.cycles % 4_000_000 < 1600) b.host.raw('?');
    });
    off();
    expect(res.errors).toEqual([]);
    expect(res.ok).toBe(160);
    expect(b.rig.vm.serial.stats.overruns).toBe(0);
    expect(b.host.badCrc).toBe(0);
    expect(minQ).toBeLessThan(8); // the queue filled: the link ran ahead of the motion
    // The firmware consumed them at the stream's rate: 160 setpoints in 1.6 s, so the host is never
    // the bottleneck at 100/s; the replies kept pace.
    expect(res.linesPerS).toBeGreaterThanOrEqual(95);
  });

  it('answers a line with a byte outside 0x20..0x7E (0x01 included) with error:6, then goes on', () => {
    const b = boot();
    for (const bad of ['\x01', '\x02', '\x7f', '\x00']) {
      const from = b.host.replies.length;
      b.host.raw(`M 9000 -9000${bad} 9000\n`);
      const r = b.host.waitFor((x) => b.host.replies.indexOf(x) >= from && /^error:/.test(x.text), 200);
      expect(r.text, JSON.stringify(bad)).toMatch(/^error:6 N\d+ bad character$/);
    }
    expect(b.host.command('M 9000 -9000 9000').reply.text).toMatch(/^ok/);
  });

  it('after a board reset mid-stream: the banner again, the queue gone, and N0 expected', () => {
    const b = boot();
    settle(b, [1500, 1500, 1500, 1200], 500);
    b.host.ok('S 9000 -9000 9000 0 20');
    b.host.ok('S 12000 -9000 9000 0 1000');
    b.rig.vm.runMs(300);
    const from = b.host.replies.length;
    b.rig.vm.reset(); // the host reopened the port: DTR
    const banner = b.host.waitFor(
      (r) => r.text.startsWith('Arm3R ') && b.host.replies.indexOf(r) >= from,
      1000,
    );
    expect(banner.crcOk).toBe(true);
    // The host carries on numbering as if nothing happened: the firmware expects N0.
    expect(b.host.command('S 9000 -9000 9000 0').reply.text).toMatch(
      /^error:3 N0 line number \d+, expected 0/,
    );
    b.host.resynchronise();
    b.host.ok('$I');
    const s = b.host.status();
    expect(s).toMatchObject({ state: 'Idle', queueFree: 32, alarm: 0 });
    // Soft start from the measured (pot) angle of the servo where the stream left it.
    const j1 = widths(b)[0]!;
    expect(j1).toBeGreaterThan(1530);
    expect(j1).toBeLessThan(1800);
  });
});
