/**
 * The link against the real Arm3R firmware: the ATmega2560 build of firmware/ running in avr8js
 * on the board desk (src/virtual-arduino/desk.ts), its USART0 as the ByteTransport. Time is the
 * simulation's: the session's clock and the streamer's `now` read the simulated clock, and the
 * desk steps the CPU 1 ms at a time, delivering the bytes and firing due timers in between. One
 * whole session end to end, the pulse widths it ends on checked against docs/protocol.md's
 * calibration formula.
 */
import { beforeAll, describe, expect, it } from 'vitest';
import { buildFirmware } from '../../tools/firmware-image';
import { BoardDesk } from '../virtual-arduino/desk';
import { expectedUs, DEFAULT_CAL } from '../../test-support/virtual-arduino/firmware-session';
import type { MotionPlan } from '../connection/types';
import { SerialLinkConnection } from './connection';

const D = Math.PI / 180;
let hex = '';
beforeAll(() => {
  hex = buildFirmware();
}, 180_000);

function simulated(options: { corrupt?: (b: Uint8Array) => Uint8Array } = {}) {
  const desk = new BoardDesk(hex, {
    rig: { startDeg: [0, 0, 0, 0] },
    ...(options.corrupt ? { toBoard: options.corrupt } : {}),
  });
  const c = new SerialLinkConnection({
    kind: 'virtual-arduino',
    label: 'Arm3R firmware in avr8js',
    openTransport: async () => desk.openTransport(),
    session: { clock: desk.clock },
  });
  /** Runs the simulation for ms, with the host's work in between every millisecond. */
  const run = (ms: number, until?: () => boolean) => desk.run(ms, until ? { until } : {});
  return { rig: desk.board.rig, c, run };
}

async function opened(s: ReturnType<typeof simulated>) {
  let done = false;
  const p = s.c.open().then(() => (done = true));
  await s.run(3000, () => done);
  await p;
}

describe('the link against the real firmware (avr8js)', { timeout: 120_000 }, () => {
  it('opens ($L limits), moves, streams with two lines damaged on the wire (rejected, resent), ends on the last setpoint', async () => {
    // Damage the first send of two setpoint lines: one digit changed, only the CRC can tell.
    const damaged = new Set<string>();
    const s = simulated({
      corrupt: (b) => {
        const m = /^N(12|25) S /.exec(String.fromCharCode(...b));
        if (!m || damaged.has(m[1]!)) return b;
        damaged.add(m[1]!);
        const x = Uint8Array.from(b);
        x[6] = x[6] === 0x39 ? 0x38 : 0x39;
        return x;
      },
    });
    await opened(s);
    expect(s.c.status().firmware).toMatchObject({ name: 'Arm3R', protocol: 1 });
    expect(s.c.limits).toEqual([
      { min: 0, max: 18000, vmax: 20000 },
      { min: -12000, max: 0, vmax: 20000 },
      { min: 0, max: 15000, vmax: 20000 },
    ]);

    let moved = false;
    const m = s.c.moveTo([100 * D, -80 * D, 80 * D]).then(() => (moved = true));
    await s.run(200, () => moved);
    await m;
    await s.run(600);
    let st = s.c.status();
    expect(st.state).toBe('idle');
    st.commanded!.forEach((v, j) => expect(v / D).toBeCloseTo([100, -80, 80][j]!, 1));
    expect(s.rig.widthsUs()[0]).toBeCloseTo(expectedUs(10000, DEFAULT_CAL[0]!), 0);

    const n = 60;
    const plan: MotionPlan = {
      periodS: 0.02,
      setpoints: Array.from({ length: n }, (_, i) => {
        const u = i / (n - 1);
        return {
          q: [(100 + 20 * u) * D, (-80 + 30 * u) * D, (80 - 10 * u) * D] as const,
          pen: 'up' as const,
        };
      }),
    };
    let result: Awaited<ReturnType<typeof s.c.run>> | null = null;
    const p = s.c.run(plan).then((r) => (result = r));
    await s.run(4000, () => result !== null);
    expect(result, 'the stream finished within 4 s of simulated time').not.toBeNull();
    await p;
    expect([...damaged].sort()).toEqual(['12', '25']);
    expect(result).toMatchObject({ completed: true, reason: null });
    expect(result!.stats.rejected).toBeGreaterThanOrEqual(2);
    expect(result!.stats.resent).toBeGreaterThanOrEqual(2);
    st = s.c.status();
    expect(st.commanded!.map((v) => Math.round(v / D))).toEqual([120, -50, 70]);
    st.measured!.forEach((v, j) => expect(Math.abs(v / D - [120, -50, 70][j]!)).toBeLessThan(3));
    expect(s.rig.widthsUs()[1]).toBeCloseTo(expectedUs(-5000, DEFAULT_CAL[1]!), 0);
  });
});
