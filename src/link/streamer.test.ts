/** The stream's own bound: how long one plan may stream, checked before any line is built. */
import { describe, expect, it } from 'vitest';
import type { MotionPlan } from '../connection/types';
import { crc16, hex4, parseReply, type StatusReport } from '../protocol';
import { manualClock } from '../../test-support/clock';
import { ProtocolSession } from './session';
import { MAX_STREAM_S, planLines, streamPlan } from './streamer';
import { TransportEvents, asciiBytes } from './transport';

const LIMITS = [0, 1, 2].map(() => ({ min: -18000, max: 18000, vmax: 60000 }));
const still = (n: number, periodS: number): MotionPlan => ({
  periodS,
  setpoints: Array.from({ length: n }, () => ({ q: [0, 0, 0] as const, pen: 'up' as const })),
});

describe('planLines: a stream lasts at most an hour', () => {
  it('an hour of setpoints is sent; a period more is refused with the figures', () => {
    expect(MAX_STREAM_S).toBe(3600);
    const hour = planLines(still(3601, 1), LIMITS);
    expect(typeof hour === 'string' ? hour : hour.lines.length).toBe(3601);
    expect(planLines(still(3602, 1), LIMITS)).toBe(
      'the plan would stream for 3601 s (3602 setpoints at 1000 ms); a stream may last at most 3600 s (one hour)',
    );
  });
  it('a plan of a billion setpoints is refused before any is read', () => {
    const huge = { periodS: 0.005, setpoints: new Array(1e9) } as unknown as MotionPlan;
    expect(planLines(huge, LIMITS)).toMatch(
      /^the plan would stream for 5000000 s \(1000000000 setpoints at 5 ms\)/,
    );
  });
});

describe('streamPlan: one time base, the session clock', () => {
  it('the drain deadline runs on the session clock (not the wall clock)', async () => {
    // Simulated time only: the board acknowledges every line but never reports its queue drained,
    // so the stream must end at its drain deadline, which only the session clock reaches.
    const clock = manualClock(5_000);
    const events = new TransportEvents();
    const line = (b: string) => asciiBytes(`${b}*${hex4(crc16(b))}\n`);
    let next = 0;
    const session = new ProtocolSession(
      {
        write: async (b) => {
          const w = String.fromCharCode(...b);
          const m = /^N(\d+) /.exec(w);
          const data = /^N\d+ \$P\*/.test(w) ? '[PERIOD:20]' : null;
          if (m)
            queueMicrotask(() => {
              next = Number(m[1]) + 1;
              if (data) events.emitData(line(data));
              events.emitData(line(`ok N${m[1]} Q31 R128`));
            });
        },
        onData: (l) => events.onData(l),
        onClose: (l) => events.onClose(l),
        close: async () => undefined,
      },
      {},
      { clock, pollMs: 0, silenceMs: 0 },
    );
    const started = session.start();
    events.emitData(line('Arm3R 0.1.0 proto:1 caps:rx=128,queue=32'));
    await started;
    const statusListeners = new Set<(s: StatusReport) => void>();
    let result: string | null | undefined;
    void streamPlan(
      {
        session,
        limits: LIMITS,
        queueSize: 32,
        drainSlackMs: 100,
        onStatus: (l) => (statusListeners.add(l), () => statusListeners.delete(l)),
        stop: new AbortController().signal,
      },
      still(3, 0.02),
    ).then((r) => (result = r.reason));
    const report = (): StatusReport => {
      const text = `<Run|C:0,0,0|F:0,0,0|P:0|Q:31|R:128|N:${next}|E:1|A:0>`;
      const s = parseReply(`${text}*${hex4(crc16(text))}`);
      if (s.kind !== 'status') throw new Error('not a status');
      return s;
    };
    for (let i = 0; i < 20 && result === undefined; i++) {
      await new Promise((r) => setTimeout(r, 0));
      clock.advance(200);
      const s = report();
      for (const l of [...statusListeners]) l(s);
    }
    expect(result).toBe('the board did not report the move finished in time');
  });
});
