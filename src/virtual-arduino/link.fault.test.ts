/**
 * Fault injection against the real Arm3R firmware (issue 5, section 3): the page's own link code
 * (SerialLinkConnection, ProtocolSession, streamer) talks to the ATmega2560 build of firmware/
 * running in avr8js on the simulated rig (fault-harness.ts), on the simulation's clock. What the
 * arm did is read from the servo pulses the firmware produced. Each test prints its figures:
 * lines sent, rejected, resent, lost.
 */
import { beforeAll, describe, expect, it } from 'vitest';
import { buildFirmware } from '../../tools/firmware-image';
import {
  angleOf,
  expectServosHold,
  figures,
  linePlan,
  opened as openLink,
} from '../../test-support/virtual-arduino/fault-helpers';
import { DEFAULT_CAL, expectedUs } from '../../test-support/virtual-arduino/firmware-session';
import { frameLine } from '../protocol';
import type { Harness } from '../../test-support/virtual-arduino/fault-harness';

const D = Math.PI / 180;
let hex = '';
beforeAll(() => {
  hex = buildFirmware();
}, 180_000);

const opened = (seed = 1, options: Parameters<typeof openLink>[2] = {}) => openLink(hex, seed, options);

describe('fault injection against the real firmware (avr8js)', { timeout: 120_000 }, () => {
  it('unplug mid-trajectory: the link says so at once and stops; the firmware holds after its watchdog; reconnect starts safe', async () => {
    const h = await opened();
    // 100 ms setpoints: the 32-slot queue holds 3.2 s of motion, more than the 1 s watchdog.
    const run = h.link.run({ ...linePlan(60), periodS: 0.1 });
    await h.run(1000);
    const unplugAt = h.now();
    h.unplug();
    const r = await h.settle(run, 100);
    const shownMs = h.now() - unplugAt;
    expect(r.completed).toBe(false);
    expect(r.reason).toContain('unplugged');
    expect(h.link.status().state).toBe('disconnected');
    expect(h.link.status().message).toContain('unplugged');
    // The board runs on: it goes on through its queue until the watchdog (1 s with no byte from
    // the host) drops the rest and holds. From then on every pulse is the same.
    h.clearPulses();
    await h.run(2200);
    const p0 = h.pulses(0);
    const lastW = p0.at(-1)!.widthUs;
    const lastMove = [...p0].reverse().find((p) => Math.abs(p.widthUs - lastW) > 0.5);
    const holdAfterMs = lastMove ? (lastMove.riseCycle / 16e6) * 1000 - unplugAt : 0;
    expect(holdAfterMs).toBeGreaterThan(800);
    expect(holdAfterMs).toBeLessThan(1000 + 2 * 20 + 5);
    const lcd = h.board.rig.vm.lcd!.text().join(' | ');
    h.clearPulses();
    await h.run(600);
    const held = [0, 1, 2].map((j) => h.pulses(j).map((p) => p.widthUs));
    held.forEach((w) => {
      expect(w.length).toBeGreaterThan(25);
      expect(Math.max(...w) - Math.min(...w)).toBeLessThanOrEqual(0.5);
    });
    const heldAt = held.map((w, j) => angleOf(j, w.at(-1)!));
    // Reconnect: the port opens (DTR resets the board), a new session, nothing resumed.
    const before = h.written().length;
    await h.settle(h.link.open(), 4000);
    const after = h.written().slice(before);
    expect(after).toMatch(/^N0 \$I\*/m);
    expect(after).not.toMatch(/ S /);
    expect(h.board.rig.vm.resets.external).toBe(1);
    const st = h.link.status();
    expect(st.state).toBe('idle');
    st.commanded!.forEach((v, j) => expect(Math.abs(v / D - heldAt[j]! / 100)).toBeLessThan(1.5));
    figures(
      'unplug mid-trajectory',
      r.stats,
      0,
      `link closed ${shownMs.toFixed(0)} ms after the unplug; the arm moved on for ${holdAfterMs.toFixed(0)} ms, then the watchdog held it at ${heldAt.join(', ')} (0.01 deg), LCD "${lcd}"; reconnect restarted there`,
    );
  });

  it('a line end lost to noise mid-stream: the link ends the partial line (LF before its poll), resends, and the move completes', async () => {
    let hit = false;
    const h = await opened(1, {
      toBoard: (b) => {
        const t = String.fromCharCode(...b);
        if (hit || !/^N32 S /.test(t)) return b; // the last setpoint: nothing follows it but polls
        hit = true;
        const x = Uint8Array.from(b);
        x[x.length - 1] = 0x58; // the LF becomes 'X': the firmware's line goes on into the next
        return x;
      },
    });
    const r = await h.settle(h.link.run(linePlan(30)), 8000);
    expect(hit).toBe(true);
    expect(r.completed, r.reason ?? '').toBe(true);
    expect(r.stats.resent).toBeGreaterThan(0);
    expect(h.link.status().commanded![0] / D).toBeCloseTo(130, 1);
    figures('one lost line end', r.stats, 0, 'the stall was broken by one LF before a status poll');
  });

  it('the board resets mid-stream: the banner is seen, the stream is aborted, the user is told', async () => {
    const h = await opened();
    const run = h.link.run(linePlan(150));
    await h.run(800);
    h.board.pressReset();
    const r = await h.settle(run, 3000);
    expect(r.completed).toBe(false);
    expect(r.reason).toMatch(/reset/);
    expect(h.link.status().message).toContain('The board reset by itself');
    await h.run(1500);
    expect(h.link.status().state).toBe('idle'); // resynchronised at N0
    const w = h.written();
    const resync = w.search(/\nN0 [^\n]*\n(?![\s\S]*\nN0 )/);
    expect(resync).toBeGreaterThan(0);
    expect(w.slice(resync)).not.toMatch(/N\d+ S /);
    figures('board reset mid-stream', r.stats, 0, 'stream aborted, nothing resent after the reset');
  });

  it('the board stops answering mid-trajectory (TX wire off, port open): the run ends at the silence limit, the stop reaches the board and the servos hold', async () => {
    const h = await opened();
    const silenceMs = h.link.session!.silenceMs;
    const run = h.link.run(linePlan(150)); // 3 s of 20 ms setpoints
    await h.run(800);
    const muteAt = h.now();
    h.mute();
    let disconnectedAt = -1;
    let mark = -1;
    const off = h.link.subscribe((s) => {
      if (s.state === 'disconnected' && disconnectedAt < 0) {
        disconnectedAt = h.now();
        mark = h.written().length;
      }
    });
    const r = await h.settle(run, silenceMs + 1000);
    off();
    const endedMs = h.now() - muteAt;
    expect(r.completed).toBe(false);
    expect(r.reason).toMatch(
      /^the board stopped answering: nothing was received from it for 3\.\d s during the move/,
    );
    expect(endedMs).toBeGreaterThanOrEqual(silenceMs);
    expect(endedMs).toBeLessThanOrEqual(silenceMs + 300);
    const st = h.link.status();
    expect(st.state).toBe('disconnected');
    expect(st.message).toMatch(/^Disconnected: the board stopped answering/);
    // After giving up the host wrote the stop and nothing else.
    await h.run(1000);
    expect(disconnectedAt).toBeGreaterThan(0);
    expect(h.written().slice(mark)).toBe('\n^');
    // The board heard it: stopped (its LCD says so) and holding still.
    const lcd = h.board.rig.vm.lcd!.text().join(' | ');
    expect(lcd).toMatch(/^Stop/);
    await expectServosHold(h);
    figures(
      'board silent mid-trajectory',
      r.stats,
      0,
      `run ended ${endedMs.toFixed(0)} ms after the board's TX went silent (limit ${silenceMs} ms); then only \\n^ was written; LCD "${lcd}"`,
    );
  });

  it('the board stops answering while a moveTo waits for its reply (no run): the command fails at the silence limit naming its line, the stop reaches the board', async () => {
    const h = await opened();
    await h.run(500);
    expect(h.link.status().state).toBe('idle');
    const silenceMs = h.link.session!.silenceMs;
    const muteAt = h.now();
    h.mute();
    let mark = -1;
    const off = h.link.subscribe((s) => {
      if (s.state === 'disconnected' && mark < 0) mark = h.written().length;
    });
    const move = h.link.moveTo([100 * D, -80 * D, 95 * D]).then(
      () => null,
      (e: Error) => e,
    );
    const e = await h.settle(move, silenceMs + 1000);
    off();
    const failedMs = h.now() - muteAt;
    expect(e).toBeInstanceOf(Error);
    expect(e!.message).toMatch(
      /^the board stopped answering: nothing was received from it for 3\.\d s while waiting for the reply to `M 10000 -8000 9500 6000`; check the USB cable and the board’s power, then connect again/,
    );
    expect(failedMs).toBeGreaterThanOrEqual(silenceMs - 250); // the last poll reply came just before
    expect(failedMs).toBeLessThanOrEqual(silenceMs + 300);
    const st = h.link.status();
    expect(st.state).toBe('disconnected');
    expect(st.message).toMatch(
      /^Disconnected: the board stopped answering: .* while waiting for the reply to `M /,
    );
    await h.run(1000);
    expect(mark).toBeGreaterThan(0);
    expect(h.written().slice(mark)).toBe('\n^');
    const lcd = h.board.rig.vm.lcd!.text().join(' | ');
    expect(lcd).toMatch(/^Stop/); // the board still hears the host: the stop latched, it holds
    await expectServosHold(h);
    figures(
      'board silent while a moveTo waits',
      { linesSent: 1, rejected: 0, resent: 0 },
      0,
      `moveTo rejected ${failedMs.toFixed(0)} ms after the board's TX went silent (limit ${silenceMs} ms); then only \\n^ was written; LCD "${lcd}"`,
    );
  });

  it('e-stop during motion: the servos hold within one servo frame', async () => {
    const h = await opened();
    const run = h.link.run(linePlan(150));
    await h.run(1000);
    h.clearPulses();
    const stopAt = h.board.rig.vm.cycles;
    h.link.stop();
    const r = await h.settle(run, 500);
    await h.run(400);
    expect(r.completed).toBe(false);
    // Pulses that began more than one 20 ms frame after the '^' reached the wire are all equal.
    const frame = 0.02 * 16e6;
    for (let j = 0; j < 3; j++) {
      const after = h.pulses(j).filter((p) => p.riseCycle > stopAt + frame + 2 * 1389);
      expect(after.length).toBeGreaterThan(10);
      const ws = after.map((p) => p.widthUs);
      expect(Math.max(...ws) - Math.min(...ws)).toBeLessThanOrEqual(0.5);
    }
    const p0 = h.pulses(0);
    const last = p0.at(-1)!.widthUs;
    const firstHeld = p0.find(
      (p, i) => p.riseCycle > stopAt && p0.slice(i).every((q) => Math.abs(q.widthUs - last) <= 0.5),
    );
    const holdMs = ((firstHeld!.riseCycle - stopAt) / 16e6) * 1000;
    expect(holdMs).toBeLessThanOrEqual(20 + 0.5);
    expect(h.link.status().state).toBe('stopped');
    figures(
      'e-stop during motion',
      r.stats,
      0,
      `first held pulse ${holdMs.toFixed(1)} ms after the stop was written`,
    );
  });

  it('user abort mid-stream: the cancel byte (0x18) freezes the servo pulses within two frames, the board is Idle (not Stop), the next move needs no $X', async () => {
    let cancelAt = -1;
    let cancels = 0;
    const h: Harness = await opened(1, {
      toBoard: (b) => {
        if (b.includes(0x18)) {
          cancels++;
          if (cancelAt < 0) cancelAt = h.board.rig.vm.cycles;
        }
        return b;
      },
    });
    const ac = new AbortController();
    const run = h.link.run(linePlan(150), { signal: ac.signal });
    await h.run(800);
    h.clearPulses();
    await h.run(200);
    const abortAt = h.board.rig.vm.cycles;
    ac.abort();
    const r = await h.settle(run, 1500);
    const settledMs = ((h.board.rig.vm.cycles - abortAt) / 16e6) * 1000;
    await h.run(800);
    expect(r).toMatchObject({ completed: false, reason: 'cancelled' });
    expect(cancelAt).toBeGreaterThanOrEqual(abortAt);
    expect(cancels).toBe(1);
    const frame = 0.02 * 16e6;
    let frozenMs = 0;
    const held: number[] = [];
    for (let j = 0; j < 3; j++) {
      const p = h.pulses(j);
      // It was moving when the user aborted...
      const before = p.filter((q) => q.riseCycle < cancelAt).map((q) => q.widthUs);
      expect(Math.max(...before) - Math.min(...before)).toBeGreaterThan(2);
      // ...and every pulse that began more than two frames after the cancel byte was written is the
      // same (the board's queue held 0.64 s more of the line, and its receive buffer more lines).
      const after = p.filter((q) => q.riseCycle > cancelAt + 2 * frame);
      expect(after.length).toBeGreaterThan(30);
      const ws = after.map((q) => q.widthUs);
      expect(Math.max(...ws) - Math.min(...ws)).toBeLessThanOrEqual(0.5);
      const last = ws.at(-1)!;
      const first = p.find(
        (q, i) => q.riseCycle > cancelAt && p.slice(i).every((x) => Math.abs(x.widthUs - last) <= 0.5),
      );
      frozenMs = Math.max(frozenMs, ((first!.riseCycle - cancelAt) / 16e6) * 1000);
      held.push(angleOf(j, last));
    }
    expect(frozenMs).toBeLessThanOrEqual(40 + 0.5);
    // Held partway along the line (90,-90,90) -> (130,-50,60) deg, short of its end.
    expect(held[0]).toBeGreaterThan(9500);
    expect(held[0]).toBeLessThan(12500);
    expect(h.link.status().state).toBe('idle');
    expect(h.link.lastReport).toMatchObject({ state: 'Idle', q: 32, alarm: 0 });
    // Not latched: a move right away, no $X.
    const m = h.link.moveTo([100 * D, -80 * D, 80 * D]);
    await h.settle(m, 1000);
    await h.run(1500);
    const want = [10000, -8000, 8000];
    for (let j = 0; j < 3; j++) {
      const a = angleOf(j, h.pulses(j).at(-1)!.widthUs);
      expect(Math.abs(a - want[j]!)).toBeLessThanOrEqual(10);
    }
    figures(
      'user abort (cancel byte) mid-stream',
      r.stats,
      0,
      `pulses frozen ${frozenMs.toFixed(1)} ms after the cancel byte was written; run resolved ${settledMs.toFixed(1)} ms after the abort; held at (${held.join(', ')})`,
    );
  });

  it('garbage in the console and on the wire: an error reply for each, nothing moves outside the limits', async () => {
    const h = await opened();
    const raw = h.link.raw!;
    const replies: string[] = [];
    for (const cmd of [
      'FOO 1 2',
      'M 30000 0 0',
      'M 9000 -13000 9000',
      'S 9000 -9000 99999 0',
      'M abc 1 2',
      '$P 2',
    ]) {
      const r = await h.settle(raw(cmd), 1000);
      replies.push(r.at(-1)!);
    }
    replies.forEach((r) => expect(r).toMatch(/^error:2\d /));
    // Bytes the console refuses to send (binary, overlong), written straight onto the wire as a
    // terminal program would: the firmware answers each line with an error and executes nothing.
    const t = h.transport()!;
    const heard: string[] = [];
    const off = t.onData((b) => heard.push(String.fromCharCode(...b)));
    const garbage = [
      '\x01\x02\xff\xfe M 9000 -9000 9000\n',
      'M ' + '9'.repeat(120) + '\n',
      frameLine(9999, 'M 18000 0 15000') + '\n',
      'S 9000 -9000 9000 0 0 0 0\n',
    ];
    for (const g of garbage) await t.write(Uint8Array.from(g, (c) => c.charCodeAt(0)));
    await h.run(600);
    off();
    const errors = heard
      .join('')
      .split('\n')
      .filter((l) => l.startsWith('error:'));
    expect(errors.length).toBeGreaterThanOrEqual(garbage.length);
    await h.run(1000);
    // Nothing moved: the pulses are still the start pose's.
    const lim = [
      [0, 18000],
      [-12000, 0],
      [0, 15000],
    ];
    for (let j = 0; j < 3; j++) {
      const ws = h
        .pulses(j)
        .slice(-40)
        .map((p) => angleOf(j, p.widthUs));
      ws.forEach((a) => expect(a >= lim[j]![0]! && a <= lim[j]![1]!).toBe(true));
      ws.forEach((a) => expect(Math.abs(a - [9000, -9000, 9000][j]!)).toBeLessThanOrEqual(30));
    }
    expect(expectedUs(9000, DEFAULT_CAL[0]!)).toBe(1500);
    const st = h.link.stats!;
    figures(
      'garbage',
      st,
      0,
      `${replies.length} console lines and ${garbage.length} raw lines, ${replies.length + errors.length} error replies`,
    );
  });
});
