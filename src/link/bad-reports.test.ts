/**
 * Impossible board reports (issue 16, section 1): lines whose CRC is right and whose numbers fit
 * their C types, but which the board cannot send (docs/protocol.md 3.7). The real firmware runs in
 * avr8js (test-support/link); a hook on the cable rewrites one kind of its lines, with a CRC that
 * matches, as a broken board (or another program speaking the protocol) would. Each is refused as
 * a protocol error that names the field, the value and what is allowed, nothing of it is shown,
 * and the host sends nothing after the stop byte.
 */
import { describe, expect, it } from 'vitest';
import type { LinkStatus } from '../connection/types';
import { connection, firmwareHex, opened, sweep } from '../../test-support/link/firmware-connection';
import { firmwareLink, type FirmwareLink } from '../../test-support/link/firmware-link';
import { crc16, hex4 } from '../protocol';
import { asciiBytes } from './transport';
import { LinkError } from './session';
import type { SerialLinkConnection } from './connection';

const FIRMWARE = { timeout: 300_000 };

/** A line's text without its CRC and line end. */
const textOf = (l: Uint8Array) => String.fromCharCode(...l).replace(/\*[0-9A-F]{4}\r?\n$/, '');
/** Lines as a board would send them: each with its right CRC. */
const forged = (...bodies: string[]) => asciiBytes(bodies.map((b) => `${b}*${hex4(crc16(b))}\n`).join(''));

/** A cable that rewrites the board's lines with `rewrite` (text without CRC -> texts) while it is set. */
function rewriter() {
  const hook: { rewrite: ((text: string) => string[] | null) | null } = { rewrite: null };
  const toHost = (l: Uint8Array) => {
    const out = hook.rewrite?.(textOf(l));
    return out ? forged(...out) : l;
  };
  return { hook, toHost };
}

/** Every status the page was shown, from now on. */
function shown(c: SerialLinkConnection): LinkStatus[] {
  const seen: LinkStatus[] = [];
  c.subscribe((s) => seen.push(s));
  return seen;
}

/** The link closed itself after the stop byte, the last thing the host wrote. */
function expectStopped(link: FirmwareLink, c: SerialLinkConnection, message: RegExp) {
  expect(c.status().state).toBe('disconnected');
  expect(c.status().message).toMatch(/cannot have sent/);
  expect(c.status().message).toMatch(message);
  expect(link.written().endsWith('\n^')).toBe(true);
}

describe('impossible board reports', FIRMWARE, () => {
  it('refuses a status commanding a joint at 2^31 - 1 centidegrees, and shows nothing of it', async () => {
    const { hook, toHost } = rewriter();
    const { link, c } = await opened({ toHost });
    const seen = shown(c);
    const before = link.written().length;
    hook.rewrite = (t) => (t.startsWith('<') ? [t.replace(/C:-?\d+/, 'C:2147483647')] : null);
    await link.run(600);
    expectStopped(
      link,
      c,
      /status C: joint 1 commanded at 2147483647 \(21474836\.47°\).*allowed -1000\.\.19000/,
    );
    // Never shown: every commanded pose the page saw is a real one (at most 180 degrees).
    for (const s of seen) for (const q of s.commanded ?? []) expect(Math.abs(q)).toBeLessThanOrEqual(Math.PI);
    // After the forged report, the stop byte and nothing else (no more polls, no lines).
    expect(link.written().slice(before)).toMatch(/^\?*\n\^$/);
    await link.run(500);
    expect(link.written().endsWith('\n^')).toBe(true);
  });

  it("refuses a commanded joint outside the board's own $L limits, beyond the soft start's 10 degrees", async () => {
    const { hook, toHost } = rewriter();
    const { link, c } = await opened({ toHost });
    // Joint 2's limits are -120..0 deg. 5 deg above them is a soft start ramping in: allowed.
    hook.rewrite = (t) => (t.startsWith('<') ? [t.replace(/C:(-?\d+),-?\d+/, 'C:$1,500')] : null);
    await link.run(500);
    expect(c.status().state).toBe('idle');
    expect(c.status().commanded![1]).toBeCloseTo((5 * Math.PI) / 180, 9);
    hook.rewrite = (t) => (t.startsWith('<') ? [t.replace(/C:(-?\d+),-?\d+/, 'C:$1,3000')] : null);
    await link.run(500);
    expectStopped(
      link,
      c,
      /joint 2 commanded at 3000 \(30\.00°\), outside the board’s own limits \(\$L\) -120\.00°\.\.0\.00° \(allowed -13000\.\.1000/,
    );
  });

  it('takes new limits typed at the console ($L) without calling the reports impossible', async () => {
    const { link, c } = await opened();
    const r = await link.settle(c.raw('$L 2 -18000 18000 20000'));
    expect(r.at(-1)).toMatch(/^ok/);
    await link.run(100); // the limits are asked again after it
    expect(c.limits[1]).toMatchObject({ min: -18000, max: 18000 });
    await link.settle(c.raw('M 9000 3000 9000'));
    await link.run(2500);
    expect(c.status().state).toBe('idle');
    expect(c.status().commanded![1]).toBeCloseTo((30 * Math.PI) / 180, 9);
  });

  it('refuses free queue slots above the queue size: no 323 % progress, no false "did not finish in time"', async () => {
    const { hook, toHost } = rewriter();
    const { link, c } = await opened({ toHost });
    let oks = 0;
    hook.rewrite = (t) => {
      const m = /^ok (N\d+) Q(\d+) (R\d+)$/.exec(t);
      return m && ++oks > 5 ? [`ok ${m[1]} Q${Number(m[2]) + 68} ${m[3]}`] : null;
    };
    const progress: { done: number; total: number }[] = [];
    const result = await link.settle(c.run(sweep(60), { onProgress: (p) => progress.push(p) }), 20_000);
    expect(result.completed).toBe(false);
    expect(result.reason).toMatch(
      /ok Q\d+: \d+ free setpoint slots, but the board’s queue has 32 \(allowed 0\.\.32\)/,
    );
    expect(result.reason).not.toMatch(/in time/);
    for (const p of progress) expect(p.done).toBeLessThanOrEqual(p.total);
    expectStopped(link, c, /ok Q/);
  });

  it('takes the queue size from the banner: a board announcing queue=16 may not report 32 free', async () => {
    const { hook, toHost } = rewriter();
    hook.rewrite = (t) => (t.startsWith('Arm3R ') ? [t.replace('queue=32', 'queue=16')] : null);
    const link = firmwareLink(firmwareHex(), { toHost });
    const c = connection(link);
    // Its first reply (ok Q32 to N0 $I) is impossible for it: opening fails with why.
    const err = await link.settle(
      c.open().catch((e: unknown) => e),
      10_000,
    );
    expect(err).toBeInstanceOf(LinkError);
    expect((err as LinkError).kind).toBe('bad-report');
    expect((err as LinkError).message).toMatch(
      /^the board sent a report it cannot have sent \(ok Q32: 32 free setpoint slots, but the board’s queue has 16 \(allowed 0\.\.16\)/,
    );
    expectStopped(link, c, /queue has 16/);
  });

  it.each([
    [
      '40 data lines',
      (cal: string) => Array.from({ length: 40 }, () => cal),
      /33 data lines before the reply to `\$C`/,
    ],
    [
      'data lines of 4 kB',
      () => Array.from({ length: 9 }, (_, i) => `[CAL:${i} ${'9'.repeat(480)}]`),
      /\d{4} bytes of data lines before the reply to `\$C` \(allowed: at most 32 lines and 4096 bytes/,
    ],
  ])(
    'caps the data lines collected while a command waits: %s is a protocol error',
    async (_, lines, message) => {
      const { hook, toHost } = rewriter();
      const { link, c } = await opened({ toHost });
      let done = false;
      hook.rewrite = (t) => {
        if (done || !t.startsWith('[CAL:')) return null;
        done = true;
        return lines(t);
      };
      const err = await link.settle(c.raw('$C').catch((e: unknown) => e));
      expect(err).toBeInstanceOf(LinkError);
      expect((err as LinkError).kind).toBe('bad-report');
      expect((err as LinkError).message).toMatch(message);
      expectStopped(link, c, message);
    },
  );
});
