/**
 * Fault injection against the real Arm3R firmware (issue 5, section 3), the long runs (line
 * noise and a flood; link.fault.test.ts has the others, so the two files run in parallel): the page's own link code
 * (SerialLinkConnection, ProtocolSession, streamer) talks to the ATmega2560 build of firmware/
 * running in avr8js on the simulated rig (fault-harness.ts), on the simulation's clock. What the
 * arm did is read from the servo pulses the firmware produced. Each test prints its figures:
 * lines sent, rejected, resent, lost.
 */
import { beforeAll, describe, expect, it } from 'vitest';
import type { RunResult } from '../connection/types';
import { buildFirmware } from '../../tools/firmware-image';
import {
  angleOf,
  figures,
  linePlan,
  opened as openLink,
} from '../../test-support/virtual-arduino/fault-helpers';

let hex = '';
beforeAll(() => {
  hex = buildFirmware();
}, 180_000);

const opened = (seed = 1, options: Parameters<typeof openLink>[2] = {}) => openLink(hex, seed, options);

describe('line noise and floods against the real firmware (avr8js)', { timeout: 170_000 }, () => {
  it('1% of bytes damaged both ways for a whole multi-point trajectory: no damaged setpoint executed, all resent, the move completes', async () => {
    const h = await opened(7);
    const plan = linePlan(20);
    h.clearPulses();
    h.faults.rate = 0.01;
    const t0 = h.now();
    const r: RunResult = await h.settle(h.link.run(plan), 90_000);
    h.faults.rate = 0;
    await h.run(300);
    const noise = h.transport()!.stats;
    expect(noise.damagedToBoard + noise.damagedToHost).toBeGreaterThan(5);
    expect(r.completed, r.reason ?? '').toBe(true);
    expect(r.stats.rejected).toBeGreaterThan(0);
    expect(r.stats.resent).toBeGreaterThan(0);
    // Every servo frame the firmware produced lies on the planned line, and progress never goes
    // back: a setpoint executed with a damaged digit would leave the line or jump back.
    const w = [0, 1, 2].map((j) => h.pulses(j).map((p) => angleOf(j, p.widthUs)));
    const frames = Math.min(...w.map((x) => x.length));
    expect(frames).toBeGreaterThan(20);
    let lastS = -1;
    for (let k = 0; k < frames; k++) {
      const s = (w[0]![k]! - 9000) / 4000;
      expect(Math.abs(w[1]![k]! - (-9000 + 4000 * s))).toBeLessThanOrEqual(60);
      expect(Math.abs(w[2]![k]! - (9000 - 3000 * s))).toBeLessThanOrEqual(60);
      expect(s).toBeGreaterThanOrEqual(lastS - 0.002);
      lastS = Math.max(lastS, s);
    }
    expect(w[0]!.at(-1)).toBeCloseTo(13000, -1);
    figures(
      '1% byte noise both ways, 20 setpoints',
      r.stats,
      0,
      `bytes damaged ${noise.damagedToBoard} of ${noise.toBoard} to the board, ${noise.damagedToHost} of ${noise.toHost} to the host; ${frames} servo frames all on the planned line; took ${((h.now() - t0) / 1000).toFixed(1)} s simulated for a 0.4 s move`,
    );
  });
  it('a flood of 1000 setpoint lines handed over at once: no receive overflow, none lost or reordered', async () => {
    const h = await opened();
    const session = h.link.session!;
    const n = 1000;
    // A zigzag on joint 1 (+1 deg on even lines) on a ramp of 0.1 deg per pair, 20 ms each: every servo frame
    // shows one setpoint, so a lost or reordered line shows in the pulses.
    const a1 = (i: number) => 9000 + ((i + 1) % 2) * 100 + Math.floor(i / 2) * 10;
    const lines = Array.from({ length: n }, (_, i) => `S ${a1(i)} -9000 9000 0 20`);
    const base = { ...session.stats };
    let done = 0;
    let refused = 0;
    const acks: number[] = [];
    const all = lines.map((body) =>
      session.send(body).then((rep) => {
        done++;
        if (!rep.ok) refused++;
        acks.push(rep.reply.kind === 'ok' ? (rep.reply.n ?? -1) : -1);
      }),
    );
    h.clearPulses();
    let maxUnanswered = 0;
    await h.run(n * 20 + 1000, () => {
      maxUnanswered = Math.max(maxUnanswered, session.unansweredBytes);
      return done === n;
    });
    await Promise.all(all);
    await h.run(32 * 20 + 200);
    const uart = h.board.rig.vm.serial.stats;
    expect(refused).toBe(0);
    expect(maxUnanswered).toBeLessThanOrEqual(128);
    expect(maxUnanswered).toBeGreaterThan(64);
    expect(uart.overruns).toBe(0);
    expect(h.written()).not.toContain('error:5');
    for (let i = 1; i < acks.length; i++) expect(acks[i]).toBe(acks[i - 1]! + 1);
    // The pulses: de-duplicated, joint 1 visits every setpoint in order.
    const seen: number[] = [];
    for (const p of h.pulses(0)) {
      const a = angleOf(0, p.widthUs);
      // Consecutive setpoints differ by at least 0.9 deg; an edge's timing moves a width by a tick.
      if (seen.length === 0 || Math.abs(seen.at(-1)! - a) > 20) seen.push(a);
    }
    const want = lines.map((_, i) => a1(i));
    const start = seen.findIndex((a) => Math.abs(a - want[0]!) <= 5);
    expect(start, `the servo did ${seen.slice(0, 6).join()}`).toBeGreaterThanOrEqual(0);
    const got = seen.slice(start, start + n);
    const off = (v: number, i: number) => got[i] === undefined || Math.abs(got[i]! - v) > 5;
    const lost = want.filter(off).length;
    const bad = want.findIndex(off);
    expect(
      bad,
      `setpoint ${bad}: want ${want.slice(bad, bad + 4).join()}, the servo did ${got.slice(bad, bad + 4).join()}`,
    ).toBe(-1);
    expect(got.length).toBe(n);
    const st = session.stats;
    figures(
      'flood of 1000 lines',
      {
        linesSent: st.linesSent - base.linesSent,
        rejected: st.rejected - base.rejected,
        resent: st.resent - base.resent,
      },
      lost,
      `UART overruns ${uart.overruns}, at most ${maxUnanswered} unanswered bytes (receive buffer 128)`,
    );
  });
});
