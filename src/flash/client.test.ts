/**
 * The STK500v2 client's waiting rules, against a scripted board on simulated time: which answer
 * it takes, when it gives up, and that unplugging or cancelling ends the wait at once.
 */
import { describe, expect, it } from 'vitest';
import { TransportEvents, type ByteTransport } from '../link/transport';
import { drivenClock } from '../driven-clock';
import { ClientError, Stk500Client } from './client';
import { encodeFrame, FrameDecoder } from './frame';
import * as cmd from './commands';

/** A board that answers each message with `answer(seq, body)` (null: silence) after `delayMs`. */
function scripted(answer: (seq: number, body: Uint8Array, n: number) => Uint8Array | null, delayMs = 2) {
  let t = 0;
  const clock = drivenClock(() => t);
  const events = new TransportEvents();
  const decoder = new FrameDecoder();
  const sent: number[] = [];
  let n = 0;
  const transport: ByteTransport = {
    async write(bytes) {
      for (const e of decoder.push(bytes)) {
        if (e.kind !== 'frame') continue;
        sent.push(e.frame.seq);
        const reply = answer(e.frame.seq, e.frame.body, n++);
        if (reply) clock.setTimeout(() => events.emitData(reply), delayMs);
      }
    },
    onData: (l) => events.onData(l),
    onClose: (l) => events.onClose(l),
    close: async () => events.emitClose(null),
  };
  /** Runs simulated time in 0.1 ms steps until `p` settles (at most 100 s). */
  const settle = async <T>(p: Promise<T>): Promise<T> => {
    let done = false;
    const q = p.finally(() => (done = true));
    q.catch(() => undefined);
    for (let i = 0; i < 1_000_000 && !done; i++) {
      t += 0.1;
      clock.fireDue();
      for (let k = 0; k < 4; k++) await Promise.resolve();
    }
    return q;
  };
  return { clock, events, transport, sent, settle, now: () => t };
}

const ok = (seq: number, body: Uint8Array) => encodeFrame(seq, Uint8Array.of(body[0]!, cmd.STATUS.OK));

describe('Stk500Client', () => {
  it('takes the answer with its sequence number and command, ignoring a late one to an earlier message', async () => {
    const b = scripted((seq, body) =>
      Uint8Array.from([...encodeFrame((seq - 1) & 0xff, Uint8Array.of(0x01, 0)), ...ok(seq, body)]),
    );
    const c = new Stk500Client(b.transport, { clock: b.clock });
    const a = await b.settle(c.exchange(cmd.loadAddress(0, true)));
    expect(a).toEqual({ kind: 'answer', body: Uint8Array.of(cmd.CMD.LOAD_ADDRESS, 0) });
    expect(c.stats.strays).toBe(1);
  });

  it('times out after the wire time, the work and the slack, then resends with a new sequence number', async () => {
    const b = scripted((seq, body, n) => (n < 2 ? null : ok(seq, body)));
    const c = new Stk500Client(b.transport, { clock: b.clock, slackMs: 20 });
    const t0 = b.now();
    const first = await b.settle(c.exchange(cmd.programFlash(new Uint8Array(256)), { workMs: 10 }));
    expect(first.kind).toBe('timeout');
    // 272 bytes out, 8 back at 86.8 us each, 10 ms of work, 20 ms slack: 54.3 ms.
    expect(b.now() - t0).toBeGreaterThan(54);
    expect(b.now() - t0).toBeLessThan(55);
    const answer = await b.settle(c.command(cmd.signOn(), { attempts: 3 }));
    expect(answer[0]).toBe(cmd.CMD.SIGN_ON);
    expect(b.sent).toEqual([1, 2, 3]);
    expect(c.stats).toMatchObject({ sent: 3, resends: 1, timeouts: 2 });
  });

  it('resends at once when the answer arrives damaged', async () => {
    const b = scripted((seq, body, n) => {
      const f = ok(seq, body);
      if (n === 0) f[6] = f[6]! ^ 0x04;
      return f;
    });
    const c = new Stk500Client(b.transport, { clock: b.clock, slackMs: 500 });
    const t0 = b.now();
    await b.settle(c.command(cmd.getParameter(cmd.PARAM.SW_MAJOR)));
    expect(c.stats.damaged).toBe(1);
    expect(b.now() - t0).toBeLessThan(10); // two 2 ms answers, not a 500 ms timeout
  });

  it('waits for an answer that is still arriving past its deadline (a slow host)', async () => {
    // Budget: 10 bytes out, 13 back, 15 ms slack = 17 ms. The answer's first byte comes at 14 ms,
    // the rest at 28 ms: past the budget, within the extension (the rest's wire time + slack).
    let events: TransportEvents | null = null;
    const b = scripted((seq, body) => {
      const f = encodeFrame(seq, Uint8Array.of(body[0]!, 0, ...new Uint8Array(4), 0));
      b.clock.setTimeout(() => events!.emitData(f.subarray(0, 1)), 14);
      b.clock.setTimeout(() => events!.emitData(f.subarray(1)), 28);
      return null;
    });
    events = b.events;
    const c = new Stk500Client(b.transport, { clock: b.clock, slackMs: 15 });
    const r = await b.settle(c.exchange(cmd.readFlash(4)));
    expect(r.kind).toBe('answer');
    // Without the first byte it would have given up at 17 ms.
    const quiet = scripted(() => null);
    const c2 = new Stk500Client(quiet.transport, { clock: quiet.clock, slackMs: 15 });
    expect((await quiet.settle(c2.exchange(cmd.readFlash(4)))).kind).toBe('timeout');
    expect(quiet.now()).toBeLessThan(17.2);
  });

  it('gives up after its attempts with no-answer, and ends at once when unplugged or cancelled', async () => {
    const b = scripted(() => null);
    const c = new Stk500Client(b.transport, { clock: b.clock });
    await expect(b.settle(c.command(cmd.signOn(), { attempts: 4 }))).rejects.toMatchObject({
      kind: 'no-answer',
    });
    expect(b.sent).toHaveLength(4);

    const p = c.exchange(cmd.signOn());
    b.events.emitClose('the USB cable was unplugged');
    await expect(p).rejects.toEqual(new ClientError('closed', 'the USB cable was unplugged'));
    await expect(c.exchange(cmd.signOn())).rejects.toMatchObject({ kind: 'closed' });

    const ac = new AbortController();
    const d = scripted(() => null);
    const c2 = new Stk500Client(d.transport, { clock: d.clock, signal: ac.signal });
    const q = c2.exchange(cmd.signOn());
    ac.abort();
    await expect(q).rejects.toMatchObject({ kind: 'aborted' });
  });
});
