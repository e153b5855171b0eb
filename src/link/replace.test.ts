/**
 * A new move replacing a streamed run (moveTo, setPen, another run): the old run's setpoints
 * already queued on the board are cancelled there (the cancel byte, 0x18) and the new move goes
 * out only once the board has reported itself Idle with an empty queue, so it starts from where
 * the arm is instead of after the rest of the old stream. On the real firmware in avr8js
 * (test-support/link/firmware-link.ts), on the board's simulated clock.
 */
import { describe, expect, it } from 'vitest';
import type { FirmwareLink } from '../../test-support/link/firmware-link';
import { D, opened, sweep } from '../../test-support/link/firmware-connection';

/** How many cancels the board acted on (each answered by [MSG:cancelled]). */
const cancelled = (link: FirmwareLink) => link.board.said().filter((l) => l === '[MSG:cancelled]').length;

const text = (b: Uint8Array) => String.fromCharCode(...b);

/**
 * Records, for each line the host writes that matches `re`, how many setpoints the board held
 * by its last report before it (what the host had to go on).
 */
function queueWhenWritten(re: RegExp) {
  const seen: number[] = [];
  let link: FirmwareLink | null = null;
  return {
    seen,
    bind: (l: FirmwareLink) => (link = l),
    toBoard: (b: Uint8Array) => {
      if (link && re.test(text(b))) seen.push(link.board.lastStatus()?.queued ?? -1);
      return b;
    },
  };
}

describe('a new move replacing a streamed run', { timeout: 300_000 }, () => {
  it('moveTo: the cancel byte goes out, and the M only after the board is Idle with its queue empty', async () => {
    const spy = queueWhenWritten(/^N\d+ M /);
    const { link, c } = await opened({ toBoard: spy.toBoard });
    spy.bind(link);
    const run = c.run(sweep(300));
    await link.run(500);
    expect((await link.board.status()).queued).toBeGreaterThan(20); // 0.4 s of setpoints queued on the board
    const m = c.moveTo([100 * D, -80 * D, 80 * D]);
    await link.run(300);
    expect(await run).toMatchObject({ completed: false, reason: 'replaced by a new move' });
    await link.run(2000);
    await m;
    const w = link.written();
    expect(w.split('\x18')).toHaveLength(2); // one cancel
    expect(w.indexOf('\n\x18')).toBeLessThan(w.search(/N\d+ M /));
    expect(w).not.toContain('^'); // not the e-stop
    expect(spy.seen).toEqual([0]); // the queue was empty when the M was written
    expect(await link.board.status()).toMatchObject({ state: 'Idle', queued: 0, c: [10000, -8000, 8000] });
    expect(cancelled(link)).toBe(1);
    // The last setpoint before the M is where the cancel found the arm: far from the sweep's end.
    expect(link.board.setpoints().length).toBeLessThan(100);
  });

  it('setPen: likewise, the pen line after the cancel and an empty queue', async () => {
    const spy = queueWhenWritten(/^N\d+ [UD]\*/);
    const { link, c } = await opened({ toBoard: spy.toBoard });
    spy.bind(link);
    const run = c.run(sweep(300));
    await link.run(500);
    const p = c.setPen('down');
    await link.run(300);
    expect(await run).toMatchObject({ completed: false, reason: 'replaced by a pen move' });
    await link.run(1000);
    await p;
    expect(spy.seen).toEqual([0]);
    expect(cancelled(link)).toBe(1);
  });

  it('a new run: the old one is cancelled on the board before the new one’s first line', async () => {
    const spy = queueWhenWritten(/^N\d+ \$P\*/); // a run's first line: it asks for the period
    const { link, c } = await opened({ toBoard: spy.toBoard });
    spy.bind(link);
    const first = c.run(sweep(300));
    await link.run(500);
    const second = c.run(sweep(20));
    await link.run(300);
    expect(await first).toMatchObject({ completed: false, reason: 'replaced by a new move' });
    await link.run(3000);
    expect(await second).toMatchObject({ completed: true });
    expect(spy.seen).toEqual([0, 0]); // both runs' first lines found an empty queue
    expect(cancelled(link)).toBe(1);
  });

  it('a board that does not confirm the cancel: the move is refused, saying so, not queued behind the old stream', async () => {
    // 100 ms setpoints: the board's queue holds 3.2 s, and every cancel byte is lost on the wire.
    const { link, c } = await opened({ toBoard: (b) => b.filter((x) => x !== 0x18) });
    const run = c.run(sweep(300, 0.1));
    await link.run(500);
    const m = c.moveTo([100 * D, -80 * D, 80 * D]).catch((e: Error) => e.message);
    await link.run(1500);
    expect((await run).reason).toMatch(/^replaced by a new move, but the board did not report itself idle/);
    expect(await m).toMatch(/The new move was not sent: the board did not confirm .* Press E-STOP/);
    expect(link.writtenLines().some((l) => / M /.test(l))).toBe(false);
    expect(c.status().message).toMatch(/not sent/);
  });

  it('a moveTo with no stream on sends no cancel byte', async () => {
    const { link, c } = await opened();
    const m = c.moveTo([100 * D, -80 * D, 80 * D]);
    await link.run(2000);
    await m;
    expect(link.written()).not.toContain('\x18');
  });
});
