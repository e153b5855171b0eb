/** Liveness on its own, on simulated time: polls, the stall's LF, the silence watch. */
import { describe, expect, it } from 'vitest';
import { manualClock } from '../../test-support/clock';
import type { StatusReport } from '../protocol';
import { Liveness } from './liveness';

function liveness(opts: { pollMs?: number; stallMs?: number; silenceMs?: number } = {}) {
  const clock = manualClock(1000);
  const written: string[] = [];
  const silences: number[] = [];
  const window = { unanswered: 0, pending: 0, lastReplyAt: 1000 };
  const l = new Liveness(
    { pollMs: opts.pollMs ?? 200, stallMs: opts.stallMs ?? 1500, silenceMs: opts.silenceMs ?? 3000 },
    {
      clock,
      ready: () => true,
      resetting: () => false,
      write: (t) => written.push(t),
      unanswered: () => window.unanswered,
      pendingLines: () => window.pending,
      lastReplyAt: () => window.lastReplyAt,
      silent: (q) => silences.push(q),
      probe: () => l.probe(),
    },
  );
  return { l, clock, written, silences, window };
}

describe('Liveness', () => {
  it('polls every pollMs with one query outstanding; an unanswered one is asked again after 1 s, after an LF', () => {
    const { l, clock, written } = liveness();
    l.startPolling();
    expect(written).toEqual(['?']);
    clock.advance(200);
    l.statusArrived();
    clock.advance(200);
    expect(written).toEqual(['?', '?']); // the first was answered; the second is not
    clock.advance(800);
    expect(written).toEqual(['?', '?']); // still outstanding: no new poll yet
    clock.advance(200);
    expect(written).toEqual(['?', '?', '\n?']);
  });

  it('the first poll of a stall goes after an LF, once', () => {
    const { l, clock, written, window } = liveness({ pollMs: 0 });
    window.unanswered = 1;
    clock.advance(1500);
    l.poll();
    l.statusArrived();
    l.poll();
    expect(written).toEqual(['\n?', '?']);
    const s = { r: 128 } as StatusReport;
    expect(l.settlesStall(s, 128)).toBe(true);
    expect(l.settlesStall({ r: 100 } as StatusReport, 128)).toBe(false); // bytes still held
  });

  it('silence: past half the limit it probes, at the limit it tells the session', () => {
    const { l, clock, written, silences } = liveness({ pollMs: 0 });
    l.startWatch();
    const unwatch = l.watchRun(() => undefined);
    clock.advance(1400);
    expect(written).toEqual([]);
    clock.advance(250);
    expect(written).toContain('\n?'); // past 1.5 s: probing
    clock.advance(1500);
    expect(silences).toHaveLength(1);
    expect(silences[0]).toBeGreaterThanOrEqual(3000);
    unwatch();
  });

  it('a byte resets the count; nothing watched (no poll, no run, no line) is no silence', () => {
    const { l, clock, silences } = liveness({ pollMs: 0 });
    l.startWatch();
    clock.advance(10_000);
    expect(silences).toEqual([]); // idle, not polling: nothing waits for the board
    l.watchRun(() => undefined);
    clock.advance(2500);
    l.byte();
    clock.advance(2500);
    expect(silences).toEqual([]);
    clock.advance(600);
    expect(silences).toHaveLength(1);
  });

  it('a page that was stalled itself (a late check) restarts the count instead of blaming the board', () => {
    const { l, clock, silences } = liveness({ pollMs: 0 });
    l.startWatch();
    l.watchRun(() => undefined);
    clock.jump(10_000);
    expect(silences).toEqual([]);
    clock.advance(3250);
    expect(silences).toHaveLength(1);
  });

  it('refuses a negative silence limit', () => {
    expect(() => liveness({ silenceMs: -1 })).toThrow(/silenceMs must be 0 or more, got -1/);
  });
});
