/** The line window on its own: numbering, the receive budget, resend and acceptance. */
import { describe, expect, it } from 'vitest';
import { manualClock } from '../../test-support/clock';
import type { Reply, StatusReport } from '../protocol';
import { LineWindow } from './line-window';
import { LinkError, type LineReply, type SessionStats } from './link-error';

function windowOf(rx = 128) {
  const written: string[] = [];
  const stats: SessionStats = { linesSent: 0, rejected: 0, resent: 0, corrupt: 0 };
  let status: StatusReport | null = null;
  const w = new LineWindow({
    clock: manualClock(),
    stats,
    rxBytes: () => rx,
    canSend: () => true,
    write: (f) => written.push(f),
    lastStatus: () => status,
  });
  const ok = (n: number): Extract<Reply, { kind: 'ok' }> => ({ kind: 'ok', n, q: 30, r: 100 });
  const err = (n: number, code: number, resend: boolean): Extract<Reply, { kind: 'error' }> => ({
    kind: 'error',
    code,
    n,
    resend,
    text: 'x',
  });
  return { w, written, stats, ok, err, setStatus: (s: StatusReport) => (status = s) };
}

const bodies = (written: string[]) => written.map((l) => l.replace(/\*[0-9A-F]{4}$/, ''));

describe('LineWindow', () => {
  it('numbers lines from N0 and keeps the unanswered bytes within the receive buffer', async () => {
    // Each framed line "N0 M 1 2 3*XXXX" is 15 bytes + LF = 16: two fit 40 bytes, the third waits.
    const { w, written, ok } = windowOf(40);
    const replies = [w.send('M 1 2 3'), w.send('M 4 5 6'), w.send('M 7 8 9')];
    expect(bodies(written)).toEqual(['N0 M 1 2 3', 'N1 M 4 5 6']);
    expect(w.unansweredBytes).toBe(32);
    // The reply to N1 accepts N0 too (its reply was lost: rule 3), and frees room for N2.
    w.ok(ok(1));
    expect(bodies(written)).toEqual(['N0 M 1 2 3', 'N1 M 4 5 6', 'N2 M 7 8 9']);
    const [r0, r1] = (await Promise.all(replies.slice(0, 2))) as LineReply[];
    expect(r0).toMatchObject({ ok: true, inferred: true });
    expect(r1).toMatchObject({ ok: true, line: written[1] });
    expect(r1!.inferred).toBeUndefined();
  });

  it('a transmission error resends that line and every one after it, in order, once all are answered', async () => {
    const { w, written, stats, ok, err } = windowOf();
    const replies = [w.send('U'), w.send('D'), w.send('U')];
    w.error(err(0, 2, true)); // N0 arrived damaged: the firmware expects N0 again
    expect(bodies(written)).toEqual(['N0 U', 'N1 D', 'N2 U']); // nothing before N1, N2 are answered
    w.error(err(0, 3, true));
    w.error(err(0, 3, true));
    expect(bodies(written).slice(3)).toEqual(['N0 U', 'N1 D', 'N2 U']);
    expect(stats).toMatchObject({ linesSent: 6, resent: 3, rejected: 3 });
    w.ok(ok(2));
    expect((await Promise.all(replies)).map((r) => r.ok)).toEqual([true, true, true]);
  });

  it('a command error rejects that line only', async () => {
    const { w, ok, err } = windowOf();
    const a = w.send('M 1 2 3');
    const b = w.send('M 99999 0 0');
    w.ok(ok(0));
    w.error(err(1, 24, false));
    expect((await a).ok).toBe(true);
    expect(await b).toMatchObject({ ok: false, reply: { code: 24 } });
  });

  it('cancelUnsent drops waiting lines of one owner and renumbers the rest without a gap', async () => {
    const { w, written } = windowOf(12); // one line at a time ("N0 U*XXXX" and its LF are 10 bytes)
    const mine = {};
    const first = w.send('U');
    const dropped = w.send('D', mine).catch((e: LinkError) => e.kind);
    const kept = w.send('U');
    expect(w.cancelUnsent('replaced', mine)).toBe(1);
    expect(await dropped).toBe('cancelled');
    w.ok({ kind: 'ok', n: 0, q: 32, r: 128 });
    await first;
    expect(bodies(written)).toEqual(['N0 U', 'N1 U']);
    w.ok({ kind: 'ok', n: 1, q: 32, r: 128 });
    expect((await kept).ok).toBe(true);
  });

  it('a stall settled by a status report: lines below its N: are accepted, the rest resent', async () => {
    const { w, written, setStatus } = windowOf();
    const a = w.send('U');
    w.send('D').catch(() => undefined);
    const s = { kind: 'status', q: 32, r: 128, next: 1 } as StatusReport;
    setStatus(s);
    w.settleStall(s);
    expect(await a).toMatchObject({ ok: true, inferred: true, reply: { q: 32, r: 128 } });
    expect(bodies(written)).toEqual(['N0 U', 'N1 D', 'N1 D']);
  });

  it('knows an expected N0 it cannot explain means the board reset', () => {
    const { w, ok } = windowOf();
    void w.send('U');
    void w.send('D');
    w.ok(ok(0));
    expect(w.expectsN0AfterReset(0, false)).toBe(true);
    expect(w.expectsN0AfterReset(2, false)).toBe(false);
    const fresh = windowOf().w;
    void fresh.send('U');
    expect(fresh.expectsN0AfterReset(0, false)).toBe(false); // N0 is ours
  });
});
