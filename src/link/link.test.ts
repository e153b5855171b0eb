/**
 * The serial link (session, streamer, connection) against the real Arm3R firmware: the ATmega2560
 * build of firmware/ in avr8js (test-support/link/firmware-link.ts), on the board's simulated
 * clock, with the wire's damage, losses and silences made by hooks on the cable. A few tests of
 * the session's own rules (no banner at all, a newer protocol, a stuck adapter, a stalled page)
 * talk to a hand-made transport on vitest's fake timers instead: no firmware says those.
 */
import { afterEach, beforeEach, describe, expect, it, vi } from 'vitest';
import type { Clock } from '../clock';
import type { MotionPlan } from '../connection/types';
import { firmwareLink, type FirmwareLink } from '../../test-support/link/firmware-link';
import { connection, D, firmwareHex, opened, sweep } from '../../test-support/link/firmware-connection';
import { SerialLinkConnection } from './connection';
import { LinkError, ProtocolSession } from './session';
import { manualClock } from '../../test-support/clock';
import { PERIOD_BUSY_MS, streamPlan } from './streamer';
import { TransportEvents, asciiBytes } from './transport';
import { LineSplitter } from './lines';
import { crc16, frameLine, hex4, parseReply } from '../protocol';
import { centidegToRad, radToCentideg } from './units';

/** The session's clock on vitest's (faked) global timers, for the hand-made transports. */
const clock: Clock = {
  now: () => Date.now(),
  setTimeout: (f: () => void, ms: number) => setTimeout(f, ms),
  clearTimeout: (h: unknown) => clearTimeout(h as never),
};

/** Hand-made transports run on fake timers; the firmware tests on the board's own clock. */
function onFakeTimers() {
  beforeEach(() => {
    vi.useFakeTimers({ now: 1_000_000 });
  });
  afterEach(() => {
    vi.useRealTimers();
  });
}

/** The board's time is simulated: a test takes seconds of it, whatever the machine's load. */
const FIRMWARE = { timeout: 300_000 };

/** How many cancels the board acted on (each answered by [MSG:cancelled]). */
const cancelled = (link: FirmwareLink) => link.board.said().filter((l) => l === '[MSG:cancelled]').length;

const wireOf = (plan: MotionPlan) =>
  plan.setpoints.map((s) => [...s.q.map(radToCentideg), s.pen === 'down' ? 1 : 0]);

describe('wire codec (local adapter)', () => {
  it('CRC-16/CCITT-FALSE check value and framing', () => {
    expect(hex4(crc16('123456789'))).toBe('29B1');
    const f = frameLine(12, 'S 9000 -4500 3000 1');
    expect(f).toMatch(/^N12 S 9000 -4500 3000 1\*[0-9A-F]{4}$/);
    expect(f.endsWith(hex4(crc16('N12 S 9000 -4500 3000 1')))).toBe(true);
  });
  it('parses replies and drops lines with a bad CRC', () => {
    const line = (b: string) => `${b}*${hex4(crc16(b))}`;
    expect(parseReply(line('ok N12 Q27 R98'))).toEqual({ kind: 'ok', n: 12, q: 27, r: 98 });
    expect(parseReply(line('error:24 N57 joint 2 angle -13000 outside -12000..0'))).toMatchObject({
      kind: 'error',
      code: 24,
      n: 57,
      resend: false,
    });
    expect(parseReply(line('error:1 N4 bad checksum'))).toMatchObject({ code: 1, resend: true });
    expect(
      parseReply(line('<Run|C:9000,-4500,3000|F:8990,-4512,2995|P:1|Q:20|R:96|N:58|E:1|A:0>')),
    ).toMatchObject({
      kind: 'status',
      state: 'Run',
      c: [9000, -4500, 3000],
      f: [8990, -4512, 2995],
      pen: 1,
      q: 20,
      r: 96,
      next: 58,
    });
    expect(parseReply('ok N12 Q27 R98*0000').kind).toBe('corrupt');
    expect(parseReply('ok N12 Q27 R98').kind).toBe('corrupt');
  });
  it('splits lines across chunks, drops empty lines and cuts runaway input', () => {
    const got: string[] = [];
    const s = new LineSplitter((l) => got.push(l), 10);
    s.push(asciiBytes('ok N1'));
    s.push(asciiBytes(' Q3\r\n\nnext\n'));
    s.push(asciiBytes('x'.repeat(25)));
    expect(got).toEqual(['ok N1 Q3', 'next', 'x'.repeat(11), 'x'.repeat(11)]);
  });
  it('converts radians to 0.01 degree and back', () => {
    expect(radToCentideg(Math.PI / 2)).toBe(9000);
    expect(radToCentideg(-45.5 * D)).toBe(-4550);
    expect(centidegToRad(9000)).toBeCloseTo(Math.PI / 2, 12);
  });
});

describe('opening the session', FIRMWARE, () => {
  it('waits for a delayed banner, then starts numbering with N0 $I and fetches the limits', async () => {
    // The board's bytes held on the wire until 1.5 s: its banner comes that late.
    const link = firmwareLink(firmwareHex(), { holdUntilMs: 1500 });
    const c = connection(link);
    let done = false;
    const p = c.open().then(() => (done = true));
    await link.run(1400);
    expect(link.board.said()[0]).toMatch(/^Arm3R 0\.1\.0 proto:1 /); // sent, not yet delivered
    expect(done).toBe(false);
    expect(c.status().state).toBe('connecting');
    expect(link.written()).toBe(''); // nothing before the banner
    await link.run(300);
    await p;
    expect(c.status().state).toBe('idle');
    expect(c.status().firmware).toMatchObject({ name: 'Arm3R', version: '0.1.0', protocol: 1 });
    expect(link.writtenLines().slice(0, 2)).toEqual([frameLine(0, '$I'), frameLine(1, '$L')]);
    expect(c.limits[1]).toEqual({ min: -12000, max: 0, vmax: 20000 });
  });

  it('takes a banner preceded by reset noise on its line', async () => {
    const { c } = await opened({
      toHost: (l, i) => (i === 0 ? Uint8Array.from([0xf0, 0x00, ...l]) : l),
    });
    expect(c.status().state).toBe('idle');
  });
});

describe('opening the session on a hand-made transport', () => {
  onFakeTimers();

  it('fails with a clear message when no banner comes, after asking once with $I', async () => {
    const events = new TransportEvents();
    const written: string[] = [];
    const c = new SerialLinkConnection({
      kind: 'webserial',
      label: 'Test board',
      session: { clock },
      openTransport: async () => ({
        write: async (b) => void written.push(String.fromCharCode(...b)),
        onData: (l) => events.onData(l),
        onClose: (l) => events.onClose(l),
        close: async () => events.emitClose(null),
      }),
    });
    const p = c.open();
    const err = p.catch((e: Error) => e);
    events.emitData(asciiBytes('hello from a sketch\n'));
    await vi.advanceTimersByTimeAsync(4100);
    const e = await err;
    expect(e).toBeInstanceOf(Error);
    expect((e as Error).message).toMatch(/did not announce itself within 4\.0 s/);
    expect((e as Error).message).toMatch(/hello from a sketch/);
    expect(e).toMatchObject({ kind: 'no-banner', detail: { heard: ['hello from a sketch'] } });
    expect(written.join('')).toBe('\n$I\n');
    expect(c.status().state).toBe('disconnected');
    expect(c.status().message).toMatch(/Arm3R firmware/);
  });

  it('refuses a different protocol version', async () => {
    const events = new TransportEvents();
    const s = new ProtocolSession(
      {
        write: async () => undefined,
        onData: (l) => events.onData(l),
        onClose: (l) => events.onClose(l),
        close: async () => undefined,
      },
      {},
      { clock },
    );
    const p = s.start().catch((e: LinkError) => e);
    const b = 'Arm3R 0.9.0 proto:2 caps:rx=128';
    events.emitData(asciiBytes(`${b}*${hex4(crc16(b))}\n`));
    await vi.advanceTimersByTimeAsync(10);
    const e = await p;
    expect(e).toMatchObject({ kind: 'protocol', detail: { banner: { version: '0.9.0', protocol: 2 } } });
    expect((e as LinkError).message).toMatch(
      /speaking protocol 2; this page speaks protocol 1\. This page is older than the board’s firmware/,
    );
  });
});

describe('moving and streaming', FIRMWARE, () => {
  it('moveTo sends M in 0.01 degree with the speed; out-of-limit targets send nothing', async () => {
    const { link, c } = await opened();
    const p = c.moveTo([90 * D, -45 * D, 30 * D]);
    await link.run(20);
    await p;
    expect(link.writtenLines()).toContain(frameLine(2, 'M 9000 -4500 3000 6000'));
    const before = link.writtenLines().length;
    await expect(c.moveTo([90 * D, 10 * D, 30 * D])).rejects.toThrow(
      /joint 2 = 10\.00 deg is outside the board's limits -120\.00\.\.0\.00 deg/,
    );
    await expect(c.moveTo([Number.NaN, 0, 0])).rejects.toThrow(/joint 1 must be a finite angle/);
    expect(link.writtenLines().length).toBe(before);
    await link.run(2000);
    expect(c.status().commanded![1]).toBeCloseTo(-45 * D, 6);
  });

  it('streams a trajectory with replies split, within 128 unanswered bytes, every setpoint in order', async () => {
    const { link, c } = await opened({ chunk: 3 });
    const plan = sweep(400, 0.01);
    let maxUnanswered = 0;
    const probe = () => (maxUnanswered = Math.max(maxUnanswered, c.session!.unansweredBytes));
    const progress: number[] = [];
    const run = c.run(plan, { onProgress: (p) => progress.push(p.done) });
    await link.run(6500, { each: probe });
    const r = await run;
    expect(r).toMatchObject({ completed: true, reason: null, stats: { rejected: 0, resent: 0 } });
    expect(r.stats.linesSent).toBe(402); // $P asked, $P 10 set, 400 S
    expect(link.board.said().filter((l) => l.startsWith('error:'))).toEqual([]); // none lost to overflow
    expect(link.board.setpoints()).toEqual(wireOf(plan));
    expect(maxUnanswered).toBeGreaterThan(64);
    expect(maxUnanswered).toBeLessThanOrEqual(128);
    expect(link.writtenLines()).toContain(frameLine(3, '$P 10'));
    expect(progress[progress.length - 1]).toBe(400);
    expect(progress.some((d) => d > 0 && d < 400)).toBe(true);
    expect((await link.board.status()).state).toBe('Idle'); // polling kept the 1 s watchdog fed for 4 s
  });

  it('a stream right after a pen move sets its period only once the board is idle: no error on the board, none on its LCD', async () => {
    const { link, c } = await opened();
    const lcd = () => link.board.rig.vm.lcd!.text();
    const errors = () => link.board.said().filter((l) => l.startsWith('error:'));
    const penThenStream = async (pen: 'up' | 'down', periodS: number) => {
      const p = c.setPen(pen);
      await link.run(20);
      await p;
      const plan = sweep(50, periodS);
      const run = c.run(plan);
      await link.run(2500);
      expect(await run).toMatchObject({ completed: true, reason: null, stats: { rejected: 0 } });
      return plan;
    };
    // A new period (10 ms; the board starts at 20): asked, then set once the pen has settled.
    const plan = await penThenStream('down', 0.01);
    expect(link.board.accepted().filter((l) => /^[DU]$/.test(l))).toEqual(['D']);
    expect(link.board.setpoints()).toEqual(wireOf(plan));
    expect(link.board.accepted().filter((l) => l.startsWith('$P'))).toEqual(['$P', '$P 10']);
    // The same period again: asked, not set (the board is busy with the pen, which would refuse it).
    await penThenStream('up', 0.01);
    expect(link.board.accepted().filter((l) => l.startsWith('$P'))).toEqual(['$P', '$P 10', '$P']);
    expect(errors()).toEqual([]);
    await link.run(500); // the LCD is redrawn a few times a second
    expect(lcd()[0]).toBe('Idle  Q32       ');
    expect(lcd().join('\n')).not.toMatch(/E\s*\d/);
  });

  it('a new period waits for an idle board at most PERIOD_BUSY_MS, then gives up without sending it', async () => {
    // A board whose status reports always say Run (re-framed with a good CRC): never idle.
    const { link, c } = await opened({
      toHost: (l) => {
        const t = String.fromCharCode(...l).replace(/\*[0-9A-F]{4}\r?\n$/, '');
        if (!t.startsWith('<Idle|')) return l;
        const body = '<Run|' + t.slice(6);
        return asciiBytes(`${body}*${hex4(crc16(body))}\n`);
      },
    });
    const t0 = link.now();
    const run = c.run(sweep(20, 0.01));
    const r = await link.settle(run, 10_000);
    expect(r.completed).toBe(false);
    expect(r.reason).toMatch(
      /^the board was still busy \(Run, 0 setpoints queued\) after 6 s, so the stream period could not be set$/,
    );
    expect(link.now() - t0).toBeGreaterThanOrEqual(PERIOD_BUSY_MS);
    expect(link.board.accepted()).not.toContain('$P 10');
    expect(link.board.setpoints()).toEqual([]);
    expect(link.board.said().filter((l) => l.startsWith('error:'))).toEqual([]);
  });

  it('says moving for the whole run, even where the board reports Idle mid-move (its queue ran dry)', async () => {
    // A board simulated slower than real time, or a busy host, lets the queue run dry between
    // setpoints: reports 3 to 6 of the run say Idle (re-framed with a good CRC).
    let reports = 0;
    const { link, c } = await opened({
      toHost: (l) => {
        const t = String.fromCharCode(...l).replace(/\*[0-9A-F]{4}\r?\n$/, '');
        if (!t.startsWith('<Run|')) return l;
        reports++;
        if (reports < 3 || reports > 6) return l;
        const body = '<Idle|' + t.slice(5);
        return asciiBytes(`${body}*${hex4(crc16(body))}\n`);
      },
    });
    const states = new Set<string>();
    let running = true;
    const run = c.run(sweep(200, 0.01)).finally(() => (running = false));
    await link.run(6000, { each: () => running && states.add(c.status().state) });
    const r = await run;
    expect(r).toMatchObject({ completed: true, reason: null });
    expect(reports).toBeGreaterThan(6);
    expect([...states]).toEqual(['moving']);
    expect(c.status().state).toBe('idle');
  });

  it('a host that does not count bytes overruns the 128-byte buffer: the firmware loses bytes and says error:5', async () => {
    const link = firmwareLink(firmwareHex());
    await link.run(3000, { until: () => link.board.said().some((l) => l.startsWith('Arm3R ')) });
    // Fill the queue so the next motion line waits in the receive buffer, then blast 600 bytes
    // more, with no regard for the replies.
    let text = '';
    for (let i = 0; i < 40; i++) text += `S 9000 -9000 9000 0 1000\n`;
    await link.transport.write(asciiBytes(text));
    await link.run(300);
    expect(link.board.said().some((l) => /^error:5 receive buffer overflow/.test(l))).toBe(true);
  });

  it('resends a line damaged on the wire, and the lines pipelined after it', async () => {
    let damaged = false;
    const { link, c } = await opened({
      toBoard: (b) => {
        const t = String.fromCharCode(...b);
        if (!damaged && t.startsWith('N20 ')) {
          damaged = true;
          const x = Uint8Array.from(b);
          x[8] = 0x40; // '@' in the middle of an angle
          return x;
        }
        return b;
      },
    });
    const plan = sweep(60);
    const run = c.run(plan);
    await link.run(3000);
    const r = await run;
    expect(damaged).toBe(true);
    expect(r.completed).toBe(true);
    expect(r.stats.rejected).toBeGreaterThanOrEqual(1);
    expect(r.stats.resent).toBeGreaterThanOrEqual(1);
    expect(link.board.setpoints()).toEqual(wireOf(plan)); // none lost, none twice, in order
    expect(link.board.heard().some((l) => l.startsWith('N20 ') && l.includes('@'))).toBe(true); // as damaged
    expect(link.board.said()).toContain('error:1 N20 bad checksum');
  });

  it('survives a reply lost to noise (bad CRC): the next ok or a status settles it', async () => {
    let hit = 0;
    const { link, c } = await opened({
      toHost: (l) => {
        const t = String.fromCharCode(...l);
        // Damage the ok of line 10 and the last line's ok.
        if (/^ok N(10|62) /.test(t)) {
          hit++;
          const x = Uint8Array.from(l);
          x[1] = 0x4b;
          return x;
        }
        return l;
      },
    });
    const plan = sweep(60);
    const run = c.run(plan);
    await link.run(5000);
    const r = await run;
    expect(hit).toBe(2);
    expect(r.completed).toBe(true);
    expect(c.session!.stats.corrupt).toBeGreaterThanOrEqual(2);
    expect(link.board.setpoints()).toEqual(wireOf(plan));
  });

  it('e-stop sends \\n^ at once, ends the stream and latches until $X', async () => {
    const { link, c } = await opened();
    const run = c.run(sweep(200));
    await link.run(500);
    c.stop();
    expect(c.status().state).toBe('stopped');
    await link.run(1);
    expect(link.written()).toContain('\n^');
    await link.run(300);
    const r = await run;
    expect(r).toMatchObject({ completed: false, reason: 'stopped (e-stop)' });
    expect((await link.board.status()).state).toBe('Stop');
    expect(link.board.setpoints().length).toBeLessThan(200);
    await link.run(300);
    expect(c.status().state).toBe('stopped');
    const refused = c.moveTo([90 * D, -90 * D, 90 * D]).catch((e: Error) => e.message);
    await link.run(30);
    expect(await refused).toMatch(/stopped, send \$X to clear \(error 25\)/);
    const clear = c.clearFault();
    await link.run(300);
    await clear;
    expect(c.status().state).toBe('idle');
  });

  it('the user abort sends the cancel byte (0x18) after the last line: the board drops its queue, stays Idle (no latch), and the next move needs no $X', async () => {
    const { link, c } = await opened();
    const ac = new AbortController();
    let settledAt = -1;
    const run = c.run(sweep(300), { signal: ac.signal }).then((r) => ((settledAt = link.now()), r));
    await link.run(500);
    expect((await link.board.status()).queued).toBeGreaterThan(20); // the board holds ~0.5 s of setpoints
    const t0 = link.now();
    ac.abort();
    await link.run(1);
    expect(settledAt).toBe(-1); // not before the board has confirmed
    await link.run(200);
    const r = await run;
    expect(r).toMatchObject({ completed: false, reason: 'cancelled' });
    expect(settledAt - t0).toBeLessThan(100);
    const w = link.written();
    expect(w.split('\x18')).toHaveLength(2); // one cancel byte
    expect(w).toContain('\n\x18');
    expect(w).not.toContain('^'); // never the e-stop
    // Nothing after the cancel byte but polls: no setpoint was written after it.
    expect(w.slice(w.indexOf('\x18') + 1).replace(/[?\n]/g, '')).toBe('');
    expect(await link.board.status()).toMatchObject({ state: 'Idle', queued: 0 });
    expect(cancelled(link)).toBe(1);
    const at = (await link.board.status()).c;
    const n = link.board.setpoints().length;
    await link.run(500);
    expect((await link.board.status()).c).toEqual(at); // it stays where it was cancelled
    expect(link.board.setpoints().length).toBe(n); // the lines in its buffer were refused (error:30)
    expect(n).toBeLessThan(300);
    expect(c.status().state).toBe('idle');
    const m = c.moveTo([90 * D, -90 * D, 90 * D]);
    await link.run(2000);
    await m;
    expect((await link.board.status()).c).toEqual([9000, -9000, 9000]);
  });

  it('abort from a feed hold (the page’s Pause, then Abort) cancels it too: Idle, not Hold', async () => {
    const { link, c } = await opened();
    const ac = new AbortController();
    const run = c.run(sweep(300), { signal: ac.signal });
    await link.run(400);
    c.hold();
    await link.run(300);
    expect((await link.board.status()).state).toBe('Hold');
    ac.abort();
    await link.run(300);
    expect(await run).toMatchObject({ completed: false, reason: 'cancelled' });
    expect(await link.board.status()).toMatchObject({ state: 'Idle', queued: 0 });
    expect(cancelled(link)).toBe(1);
  });

  it('an abort before any setpoint was written, a run that finished, and an e-stop send no cancel byte', async () => {
    const { link, c } = await opened();
    const ac = new AbortController();
    ac.abort();
    const early = c.run(sweep(50), { signal: ac.signal });
    await link.run(100);
    expect(await early).toMatchObject({ completed: false });
    const done = c.run(sweep(20));
    await link.run(2000);
    expect(await done).toMatchObject({ completed: true });
    const ac2 = new AbortController();
    const run = c.run(sweep(300), { signal: ac2.signal });
    await link.run(500);
    c.stop(); // the page's E-STOP: '^', latched; the run's own signal may abort after it
    ac2.abort();
    await link.run(300);
    expect(await run).toMatchObject({ completed: false, reason: 'stopped (e-stop)' });
    expect(link.written()).not.toContain('\x18');
    expect((await link.board.status()).state).toBe('Stop');
  });

  it('a cancel byte lost on the wire is sent again when a later report still shows the board running', async () => {
    let drop = true;
    const { link, c } = await opened({
      toBoard: (b) => {
        if (drop && b.includes(0x18)) {
          drop = false;
          return b.filter((x) => x !== 0x18);
        }
        return b;
      },
    });
    const ac = new AbortController();
    const run = c.run(sweep(300), { signal: ac.signal });
    await link.run(500);
    ac.abort();
    await link.run(600);
    expect(await run).toMatchObject({ completed: false, reason: 'cancelled' });
    expect(link.written().split('\x18').length - 1).toBeGreaterThanOrEqual(2);
    expect(await link.board.status()).toMatchObject({ state: 'Idle', queued: 0 });
    expect(cancelled(link)).toBe(1);
  });

  it('a board that never confirms the cancel: the run still ends, within cancelWaitMs, saying so', async () => {
    const { link, c } = await opened({ toBoard: (b) => b.filter((x) => x !== 0x18) });
    const ac = new AbortController();
    let settledAt = -1;
    // 100 ms setpoints: the board's queue holds 3.2 s, so without the cancel it keeps running.
    const run = c.run(sweep(300, 0.1), { signal: ac.signal }).then((r) => ((settledAt = link.now()), r));
    await link.run(500);
    const t0 = link.now();
    ac.abort();
    await link.run(1200);
    const r = await run;
    expect(settledAt - t0).toBeGreaterThanOrEqual(1000);
    expect(settledAt - t0).toBeLessThan(1100);
    expect(r.reason).toMatch(/^cancelled, but the board did not report itself idle within 1\.0 s/);
  });

  it('lines of a cancelled run that come back for a resend (damaged on the wire) are never written again; numbering carries on', async () => {
    const ac = new AbortController();
    let damagedBody = '';
    const { link, c } = await opened({
      toBoard: (b) => {
        const t = String.fromCharCode(...b);
        const m = /^N(\d+) (S [^*]*)\*/.exec(t);
        if (!damagedBody && m && Number(m[1]) >= 12) {
          damagedBody = m[2]!;
          ac.abort(); // the user aborts while this line is on its way, damaged
          const d = b.slice();
          const k = t.indexOf('S') + 2;
          d[k] = d[k]! ^ 0x01; // one digit changed: error:1, then error:3 for the ones after
          return d;
        }
        return b;
      },
    });
    const run = c.run(sweep(300), { signal: ac.signal });
    await link.run(600);
    expect(await run).toMatchObject({ completed: false, reason: 'cancelled' });
    expect(damagedBody).not.toBe('');
    const lines = link.writtenLines();
    expect(lines.filter((l) => l.includes(damagedBody))).toHaveLength(1); // not resent
    expect(await link.board.status()).toMatchObject({ state: 'Idle', queued: 0 });
    expect(c.session!.stats.resent).toBe(0);
    const m = c.moveTo([90 * D, -90 * D, 90 * D]); // numbered where the board expects: ok, not error:3
    await link.run(2000);
    await m;
    expect((await link.board.status()).c).toEqual([9000, -9000, 9000]);
    // From the cancel on the board never found a line out of sequence (no error:3).
    const said = link.board.said();
    expect(said.slice(said.indexOf('[MSG:cancelled]')).filter((l) => l.startsWith('error:3'))).toEqual([]);
  });

  it('unplugging mid-stream ends the run and says so', async () => {
    const { link, c } = await opened();
    const run = c.run(sweep(200));
    await link.run(400);
    link.unplug('the USB cable was unplugged');
    const r = await run;
    expect(r.completed).toBe(false);
    expect(r.reason).toMatch(/unplugged/);
    expect(c.status().state).toBe('disconnected');
    expect(c.status().message).toMatch(/Disconnected: the USB cable was unplugged/);
    await expect(c.moveTo([90 * D, -90 * D, 90 * D])).rejects.toThrow(/not connected/);
  });

  it('a board reset mid-stream (banner again) aborts the stream, tells the user and resynchronises at N0', async () => {
    const { link, c } = await opened();
    const run = c.run(sweep(200));
    await link.run(500);
    link.reset();
    await link.run(600);
    const r = await run;
    expect(r.completed).toBe(false);
    expect(r.reason).toMatch(/board reset/);
    expect(c.status().message).toMatch(/The board reset by itself/);
    const after = link.writtenLines();
    expect(after).toContain(frameLine(0, '$I'));
    const move = c.moveTo([100 * D, -90 * D, 90 * D]);
    await link.run(50);
    await move;
    expect(link.writtenLines()).toContain(frameLine(2, 'M 10000 -9000 9000 6000'));
  });

  it('a plan with a setpoint outside the limits or a bad period sends nothing', async () => {
    const { link, c } = await opened();
    const before = link.writtenLines().length;
    const bad = sweep(10);
    const r1 = await c.run({
      ...bad,
      setpoints: [...bad.setpoints, { q: [90 * D, 5 * D, 90 * D], pen: 'up' }],
    });
    expect(r1.reason).toMatch(/setpoint 10: joint 2 = 5\.00 deg is outside/);
    const r2 = await c.run({ ...bad, periodS: 0.0125 });
    expect(r2.reason).toMatch(/whole number of milliseconds from 5 to 1000, got 12\.5 ms/);
    expect(link.writtenLines().length).toBe(before);
  });

  it('the console sends raw lines numbered and returns the reply lines; framing typed by hand is refused', async () => {
    const { link, c } = await opened();
    const p = c.raw('$L');
    await link.run(30);
    expect(await p).toEqual([
      '[LIM:1 0 18000 20000]',
      '[LIM:2 -12000 0 20000]',
      '[LIM:3 0 15000 20000]',
      'ok Q32 R128',
    ]);
    const q = c.raw('M 30000 0 0');
    await link.run(30);
    expect(await q).toEqual(['error:24 joint 1 angle 30000 outside 0..18000']);
    await expect(c.raw('N5 $I*1234')).rejects.toThrow(/without a line number or checksum/);
    await expect(c.raw('   ')).rejects.toThrow(/Type a command first/);
  });
});

describe('more failure modes', FIRMWARE, () => {
  it('a board reset whose banner is lost is recognised by error:3 expecting N0, and the session resynchronises', async () => {
    let dropBanner = false;
    const { link, c } = await opened({
      toHost: (l) => (dropBanner && String.fromCharCode(...l).startsWith('Arm3R ') ? new Uint8Array(0) : l),
    });
    const run = c.run(sweep(200));
    await link.run(400);
    dropBanner = true;
    link.reset();
    await link.run(1500);
    const r = await run;
    expect(r.completed).toBe(false);
    expect(r.reason).toMatch(/board reset/);
    expect((await link.board.status()).next).toBeGreaterThan(0); // N0 $I (and $L) went through again
  });

  it('a feed hold at the end of a stream does not time the run out; resume finishes it', async () => {
    const { link, c } = await opened();
    const run = c.run(sweep(40));
    await link.run(300);
    c.hold();
    await link.run(5000);
    expect((await link.board.status()).state).toBe('Hold');
    let done = false;
    void run.then(() => (done = true));
    await link.run(10);
    expect(done).toBe(false);
    c.resume();
    await link.run(2000);
    expect(await run).toMatchObject({ completed: true });
  });
});

describe('a board that stops answering (the port stays open)', FIRMWARE, () => {
  const text = (b: Uint8Array) => String.fromCharCode(...b);
  /** Where the host's writes stood when the link first showed disconnected. */
  function markOnDisconnect(link: FirmwareLink, c: SerialLinkConnection) {
    const at = { written: -1, time: -1, queued: -1, state: '' };
    c.subscribe((s) => {
      if (s.state === 'disconnected' && at.written < 0) {
        at.written = link.written().length;
        at.time = link.now();
        // The board's last report (to the host's polls, which it still answered, unheard).
        at.queued = link.board.lastStatus()?.queued ?? -1;
        at.state = link.board.lastStatus()?.state ?? '';
      }
    });
    return at;
  }

  it('silent mid-stream: the run ends at the silence limit, the stop is sent and nothing after it, the link shows disconnected and why', async () => {
    let silent = false;
    const { link, c } = await opened({ toHost: (l) => (silent ? new Uint8Array(0) : l) });
    expect(c.session!.silenceMs).toBe(3000);
    const at = markOnDisconnect(link, c);
    let settledAt = -1;
    const run = c.run(sweep(300)).then((r) => ((settledAt = link.now()), r));
    await link.run(500);
    expect((await link.board.status()).state).toBe('Run');
    silent = true; // the firmware runs on and hears the host, but not one byte comes back
    const t0 = link.now();
    await link.run(2800);
    expect(settledAt).toBe(-1);
    expect(c.status().state).not.toBe('disconnected');
    await link.run(500);
    expect(settledAt).toBeGreaterThan(0);
    expect(settledAt - t0).toBeGreaterThanOrEqual(3000);
    expect(settledAt - t0).toBeLessThanOrEqual(3000 + 260);
    const r = await run;
    expect(r.completed).toBe(false);
    expect(r.reason).toMatch(
      /^the board stopped answering: nothing was received from it for 3\.\d s during the move/,
    );
    expect(r.reason).toMatch(/a stop was sent; check the USB cable .* connect again/);
    const st = c.status();
    expect(st.state).toBe('disconnected');
    expect(st.message).toMatch(
      /^Disconnected: the board stopped answering: nothing was received from it for 3\.\d s/,
    );
    expect(c.session).toBeNull();
    // From the moment it gave up the host wrote the stop and nothing else: no motion line, no poll.
    await link.run(2000);
    expect(at.written).toBeGreaterThan(0);
    expect(link.written().slice(at.written)).toBe('\n^');
    expect((await link.board.status()).state).toBe('Stop'); // the half-alive board heard it and holds
    expect(link.board.setpoints().length).toBeLessThan(300);
    await expect(c.moveTo([90 * D, -90 * D, 90 * D])).rejects.toThrow(/not connected/);
  });

  it('silent while the queue drains (every line acknowledged, waiting for Idle): the run ends at the limit, not never', async () => {
    let silent = false;
    // 40 setpoints of 100 ms (N4..N43, after $P asked and $P 100 set): when the last is
    // acknowledged (ok N43) the queue holds 3.2 s more.
    const { link, c } = await opened(
      {
        toHost: (l) => {
          if (silent) return new Uint8Array(0);
          if (/^ok N43 /.test(text(l))) silent = true; // this ok still gets through, then nothing
          return l;
        },
      },
      { silenceMs: 2000 },
    );
    const at = markOnDisconnect(link, c);
    const sent: number[] = [];
    let settledAt = -1;
    let silentAt = -1;
    const run = c
      .run(sweep(40, 0.1), { onProgress: (p) => sent.push(p.sent) })
      .then((r) => ((settledAt = link.now()), r));
    await link.run(3000, { until: () => silent });
    if (silent) silentAt = link.now();
    expect(silentAt).toBeGreaterThan(0);
    await link.run(10);
    expect(sent.at(-1)).toBe(40); // every setpoint acknowledged: the run is in its drain wait
    expect((await link.board.status()).queued).toBeGreaterThan(20);
    await link.run(2400);
    expect(settledAt).toBeGreaterThan(0);
    expect(settledAt - silentAt).toBeGreaterThanOrEqual(2000);
    expect(settledAt - silentAt).toBeLessThanOrEqual(2000 + 260);
    const r = await run;
    expect(r.completed).toBe(false);
    expect(r.reason).toMatch(
      /^the board stopped answering: nothing was received from it for 2\.\d s during the move/,
    );
    expect(c.status().state).toBe('disconnected');
    expect(c.status().message).toMatch(/the board stopped answering/);
    // The board did not wait for the host: its polls unanswered, the host asks again only after
    // 1 s, and the firmware's 1 s stream watchdog held the arm first (Alarm, its queue dropped).
    expect(at.state).toBe('Alarm');
    await link.run(500);
    expect(link.written().slice(at.written)).toBe('\n^');
    expect((await link.board.status()).state).toBe('Stop'); // and the stop latched
  });

  it('a board that keeps talking but whose status reports are lost or garbled for 6 s keeps its run; the late Idle completes it', async () => {
    let damage = false;
    let reports = 0;
    const { link, c } = await opened({
      toHost: (l) => {
        if (!damage || l[0] !== 0x3c /* '<' */) return l;
        // Every status report lost or garbled, in turn: a lost poll is asked again only after 1 s
        // (or by the silence watch's probe), so in the drain the board's bytes come seconds apart,
        // and none of its reports is readable.
        if (reports++ % 2 === 0) return new Uint8Array(0);
        const x = Uint8Array.from(l);
        x[3] = x[3]! ^ 0x04;
        return x;
      },
    });
    const s = c.session!;
    const corrupt0 = s.stats.corrupt;
    let settled = false;
    let maxGap = 0;
    const gaps = () => (maxGap = Math.max(maxGap, link.now() - s.lastByteAt));
    damage = true;
    const run = c.run(sweep(40)).then((r) => ((settled = true), r)); // 0.8 s of setpoints
    // The old drain deadline (queue time + 2 s slack, about 2.7 s) passes, twice; the run must
    // still be waiting.
    await link.run(6000, { each: gaps });
    expect(settled).toBe(false);
    expect((await link.board.status()).state).toBe('Idle'); // the board is long done; only its reports are lost
    expect(c.status().state).not.toBe('disconnected');
    expect(s.stats.corrupt - corrupt0).toBeGreaterThanOrEqual(2);
    expect(maxGap).toBeGreaterThan(1000); // far above the 200 ms poll period
    expect(maxGap).toBeLessThan(s.silenceMs);
    damage = false;
    await link.run(1500);
    expect(settled).toBe(true);
    expect(await run).toMatchObject({ completed: true, reason: null });
    expect(c.status().state).toBe('idle');
    expect(s.isOpen).toBe(true);
  });
});

describe('the silence rules on a hand-made transport', () => {
  onFakeTimers();

  it('abandon() with a stuck adapter (a write that never finishes): the session ends at once and the port is closed anyway', async () => {
    const events = new TransportEvents();
    const written: string[] = [];
    let stuck = false;
    let closedAt = -1;
    const reasons: string[] = [];
    const s = new ProtocolSession(
      {
        write: (b) => {
          if (stuck) return new Promise<void>(() => undefined);
          written.push(String.fromCharCode(...b));
          return Promise.resolve();
        },
        onData: (l) => events.onData(l),
        onClose: (l) => events.onClose(l),
        close: async () => void (closedAt = Date.now()),
      },
      { closed: (r) => reasons.push(r) },
      { clock, pollMs: 0 },
    );
    const line = (b: string) => asciiBytes(`${b}*${hex4(crc16(b))}\n`);
    const started = s.start();
    events.emitData(line('Arm3R 0.1.0 proto:1 caps:rx=128,queue=32'));
    await vi.advanceTimersByTimeAsync(1);
    events.emitData(line('ok N0 Q32 R128'));
    await started;
    stuck = true;
    s.probe(); // this write never finishes
    const t0 = Date.now();
    const pending = s.send('$I');
    const failed = pending.catch((e: Error) => e.message);
    s.abandon('the board stopped answering');
    expect(reasons).toEqual(['the board stopped answering']);
    expect(s.isOpen).toBe(false);
    expect(await failed).toBe('the board stopped answering');
    await vi.advanceTimersByTimeAsync(300);
    expect(closedAt - t0).toBe(250);
    expect(written.join('')).not.toContain('N1 '); // nothing queued behind the stuck write went out
  });

  it('the silence watch does not blame the board for time this page itself was stalled (a check far later than asked)', async () => {
    // A run on a real session whose transport acknowledges every line at once, on a hand-driven
    // clock; no status report ever comes (and no polling), so the run sits in its drain wait.
    const manual = manualClock();
    /** Moves the clock to `to`, firing due timers at their times, or in one jump (a stall). */
    const advance = (to: number, jump = false) =>
      jump ? manual.jump(to - manual.now()) : manual.advanceTo(to);
    const events = new TransportEvents();
    const line = (b: string) => asciiBytes(`${b}*${hex4(crc16(b))}\n`);
    const abandoned: string[] = [];
    const session = new ProtocolSession(
      {
        write: async (b) => {
          const w = String.fromCharCode(...b);
          const m = /^N(\d+) /.exec(w);
          // The stream first asks the period ($P alone): the board's is the plan's (20 ms).
          const data = /^N\d+ \$P\*/.test(w) ? '[PERIOD:20]' : null;
          if (m)
            queueMicrotask(() => {
              if (data) events.emitData(line(data));
              events.emitData(line(`ok N${m[1]} Q31 R128`));
            });
        },
        onData: (l) => events.onData(l),
        onClose: (l) => events.onClose(l),
        close: async () => undefined,
      },
      { closed: (r) => abandoned.push(r) },
      { clock: manual, pollMs: 0 },
    );
    const started = session.start();
    events.emitData(line('Arm3R 0.1.0 proto:1 caps:rx=128,queue=32'));
    await started;
    const probes: number[] = [];
    const probe = session.probe.bind(session);
    session.probe = () => (probes.push(manual.now()), probe());
    const stop = new AbortController();
    let result: string | null | undefined;
    void streamPlan(
      {
        session,
        limits: stubLimits,
        queueSize: 32,
        onStatus: () => () => undefined,
        stop: stop.signal,
      },
      sweep(5),
    ).then((r) => (result = r.reason));
    await vi.advanceTimersByTimeAsync(1); // the acknowledgements (microtasks)
    expect(session.queuedLines).toBe(0);
    advance(1000); // the board answered until here...
    events.emitData(asciiBytes('garbled\n'));
    advance(1500);
    advance(6500, true); // ...then the page froze for 5 s: no timer ran
    events.emitData(asciiBytes('garbled\n')); // and the board's bytes, waiting all along, are delivered
    advance(8000);
    await vi.advanceTimersByTimeAsync(1);
    expect(abandoned).toEqual([]);
    expect(result).toBeUndefined(); // still waiting for the Idle report
    // A real silence from here still ends it, at the limit, after asking (probes) past half of it.
    advance(8000 + 4000);
    await vi.advanceTimersByTimeAsync(1);
    expect(abandoned).toHaveLength(1);
    expect(result).toMatch(
      /^the board stopped answering: nothing was received from it for 3\.0 s during the move/,
    );
    expect(probes.length).toBeGreaterThanOrEqual(5);
    expect(probes[0]! - 6500).toBeGreaterThanOrEqual(1500);
  });
});

describe(
  'a command waiting for its reply when the board stops answering (no run, the port stays open)',
  FIRMWARE,
  () => {
    /** A connection whose board hears the host but from `mute()` on sends not one byte back. */
    async function muteable() {
      let silent = false;
      const { link, c } = await opened({ toHost: (l) => (silent ? new Uint8Array(0) : l) });
      await link.run(500);
      const at = { written: -1 };
      c.subscribe((s) => {
        if (s.state === 'disconnected' && at.written < 0) at.written = link.written().length;
      });
      return { link, c, at, mute: () => (silent = true) };
    }

    const home = [90 * D, -90 * D, 90 * D] as const;
    it.each([
      ['moveTo', 'M 9000 -9000 9000 6000', (c: SerialLinkConnection) => c.moveTo(home)],
      ['setPen', 'D', (c: SerialLinkConnection) => c.setPen('down')],
      ['clearFault', '$X', (c: SerialLinkConnection) => c.clearFault()],
      ['a console line', '$L', (c: SerialLinkConnection) => c.raw('$L')],
    ] as const)(
      '%s is rejected at the silence limit, naming the line and what to do; the stop is written and nothing after it',
      async (_name, body, command) => {
        const { link, c, at, mute } = await muteable();
        mute();
        const t0 = link.now();
        let failedAt = -1;
        const p = command(c).then(
          () => 'resolved',
          (e: Error) => ((failedAt = link.now()), e),
        );
        await link.run(2500);
        expect(failedAt).toBe(-1); // a board can be silent a while (a lost poll)
        expect(c.status().state).not.toBe('disconnected');
        await link.run(1000);
        const e = await p;
        expect(e).toBeInstanceOf(LinkError);
        expect((e as LinkError).kind).toBe('timeout');
        expect((e as LinkError).message).toMatch(
          /^the board stopped answering: nothing was received from it for 3\.\d s /,
        );
        expect((e as LinkError).message.replace(/3\.\d s/, '3.x s')).toBe(
          `the board stopped answering: nothing was received from it for 3.x s while waiting for the reply to \`${body}\`; ` +
            'check the USB cable and the board’s power, then connect again (that resets the board)',
        );
        expect(failedAt - t0).toBeGreaterThanOrEqual(2700); // the last byte came up to a poll before
        expect(failedAt - t0).toBeLessThanOrEqual(3000 + 260);
        const st = c.status();
        expect(st.state).toBe('disconnected');
        expect(st.message).toMatch(
          new RegExp(
            `^Disconnected: the board stopped answering: nothing was received from it for 3\\.\\d s while waiting for the reply to \`${body.replace(/\$/g, '\\$')}\`\\. A stop was sent`,
          ),
        );
        expect(link.board.heard().some((l) => l.includes(` ${body}*`))).toBe(true); // the board got it
        await link.run(3000);
        expect(at.written).toBeGreaterThan(0);
        expect(link.written().slice(at.written)).toBe('\n^');
        expect((await link.board.status()).state).toBe('Stop');
      },
    );

    it('every command pending at the time fails, each naming its own line', async () => {
      const { link, c, mute } = await muteable();
      mute();
      const a = c.moveTo(home).catch((e: Error) => e.message);
      const b = c.raw('$I').catch((e: Error) => e.message);
      await link.run(3500);
      expect(await a).toMatch(/while waiting for the reply to `M 9000 -9000 9000 6000`; check the USB cable/);
      expect(await b).toMatch(/while waiting for the reply to `\$I`; check the USB cable/);
    });

    it('a slow but talking board is not failed: a line waiting 8 s behind a full queue (1 s setpoints) gets its ok', async () => {
      const { link, c } = await opened();
      const s = c.session!;
      const period = s.send('$P 1000');
      await link.run(50);
      expect((await period).ok).toBe(true);
      const t0 = link.now();
      const answered: number[] = [];
      const lines = Array.from({ length: 40 }, (_, i) =>
        s.send(`S ${9000 + i * 10} -9000 9000 0`).then((r) => {
          answered[i] = link.now() - t0;
          return r;
        }),
      );
      await link.run(9000);
      const last = await lines[39]!;
      expect(last.ok).toBe(true);
      expect(answered[39]).toBeGreaterThan(2 * s.silenceMs); // unanswered far longer than the limit
      expect(s.isOpen).toBe(true);
      expect(c.status().state).not.toBe('disconnected');
      expect(link.written()).not.toContain('^');
      c.stop();
      await c.close();
    });

    it('a board silent while idle (its status polls unanswered) is given up at the limit too, saying so', async () => {
      const { link, c, at, mute } = await muteable();
      expect(c.status().state).toBe('idle');
      mute();
      const t0 = link.now();
      let at2 = -1;
      c.subscribe((st) => {
        if (st.state === 'disconnected' && at2 < 0) at2 = link.now();
      });
      await link.run(2500);
      expect(c.status().state).toBe('idle');
      await link.run(1000);
      expect(at2 - t0).toBeLessThanOrEqual(3000 + 260);
      expect(c.status().state).toBe('disconnected');
      expect(c.status().message).toMatch(
        /^Disconnected: the board stopped answering: nothing was received from it for 3\.\d s while idle \(a live board answers every status poll\)\. A stop was sent and the link closed; check the USB cable/,
      );
      await link.run(1000);
      expect(link.written().slice(at.written)).toBe('\n^');
    });

    it('without polling (pollMs 0) an idle board may be silent; a command counts from when it was sent', async () => {
      let silent = false;
      const { link, c } = await opened({ toHost: (l) => (silent ? new Uint8Array(0) : l) }, { pollMs: 0 });
      silent = true;
      await link.run(10_000);
      expect(c.status().state).toBe('idle');
      const t0 = link.now();
      let failedAt = -1;
      const p = c.setPen('down').catch((e: Error) => ((failedAt = link.now()), e.message));
      await link.run(3500);
      expect(await p).toMatch(/^the board stopped answering: .* while waiting for the reply to `D`/);
      expect(failedAt - t0).toBeGreaterThanOrEqual(3000);
      expect(failedAt - t0).toBeLessThanOrEqual(3000 + 260);
    });
  },
);

const stubLimits = [
  { min: 0, max: 18000, vmax: 20000 },
  { min: -12000, max: 0, vmax: 20000 },
  { min: 0, max: 15000, vmax: 20000 },
];
