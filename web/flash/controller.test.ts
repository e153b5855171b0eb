/**
 * The page's FlashController (controller.ts) over the real Mega bootloader in avr8js, on
 * simulated time (test-support/flash/flash-bench.ts): the states a view shows, in order, for a
 * flash that works, a file that is not an image (refused before the board is touched), and the
 * cable pulled mid-write (the message, the controller free again, and a retry after replugging
 * that works). Web Serial's and the Virtual Arduino's targets are this with their own open,
 * reset and clock.
 */
import { expect, it } from 'vitest';
import { flashBench, testImage } from '../../test-support/flash/flash-bench';
import { buildFixture } from '../../test-support/virtual-arduino/avr-fixtures/build';
import { FlashController, type FlashState, type FlashTarget } from './controller';

const image = testImage(buildFixture('uart_echo'), 4);

function setup() {
  const bench = flashBench({ app: buildFixture('blink') });
  const ctrl = new FlashController();
  const states: FlashState[] = [];
  ctrl.subscribe((s) => states.push(s));
  let opens = 0;
  const finished: string[] = [];
  const target: FlashTarget = {
    label: 'the test board',
    open: async () => (opens++ === 0 ? bench.transport() : bench.replug()),
    reset: () => bench.reset(),
    clock: bench.clock,
    finish: async (result) => {
      finished.push(result.ok ? 'ok' : result.failure.kind);
      return result.ok ? 'Connected.' : undefined;
    },
  };
  return { bench, ctrl, states, target, opens: () => opens, finished: () => finished };
}

it('shows sync, then writing and checking with progress, then done with the target’s note', async () => {
  const t = setup();
  const r = await t.bench.settle(t.ctrl.install(t.target, { name: 'echo.hex', image, arm3r: false }), 60_000);
  expect(r.ok).toBe(true);
  const phases = t.states.map((s) => (s.kind === 'running' ? (s.progress?.phase ?? 'start') : s.kind));
  // Each phase in order, none after the next began.
  const order = phases.filter((p, i) => p !== phases[i - 1]);
  expect(order).toEqual(['start', 'sync', 'write', 'verify', 'leave', 'done']);
  const writes = t.states.flatMap((s) =>
    s.kind === 'running' && s.progress?.phase === 'write' ? [s.progress] : [],
  );
  expect(writes.at(-1)).toMatchObject({ done: 1024, total: 1024 });
  expect(t.ctrl.state).toMatchObject({ kind: 'done', note: 'Connected.', report: { bytes: 1024, pages: 4 } });
  expect(t.ctrl.busy).toBe(false);
  expect(t.finished()).toEqual(['ok']);
});

it('refuses a file that is not Intel HEX without opening the board', async () => {
  const t = setup();
  const r = await t.ctrl.install(t.target, { name: 'notes.hex', image: 'hello\n', arm3r: false });
  expect(r.ok).toBe(false);
  expect(t.ctrl.state).toMatchObject({ kind: 'failed', failure: { kind: 'image' } });
  expect(t.opens()).toBe(0);
});

it('the cable pulled mid-write: says the bootloader is intact, is free again, and a retry after replugging works', async () => {
  const t = setup();
  const off = t.ctrl.subscribe((s) => {
    if (s.kind === 'running' && s.progress?.phase === 'write' && s.progress.done >= 512) {
      off();
      t.bench.unplug('the USB cable was unplugged');
    }
  });
  const r = await t.bench.settle(t.ctrl.install(t.target, { name: 'echo.hex', image, arm3r: false }), 60_000);
  expect(r.ok).toBe(false);
  expect(t.ctrl.state).toMatchObject({ kind: 'failed', failure: { kind: 'unplugged' } });
  expect(t.ctrl.state.kind === 'failed' && t.ctrl.state.failure.message).toMatch(
    /Its bootloader is intact .* installing again works/,
  );
  expect(t.ctrl.busy).toBe(false);
  const again = await t.bench.settle(
    t.ctrl.install(t.target, { name: 'echo.hex', image, arm3r: false }),
    60_000,
  );
  expect(again.ok).toBe(true);
  expect(Array.from(t.bench.board.rig.vm.flashBytes().subarray(0, image.length))).toEqual(Array.from(image));
  expect(t.finished()).toEqual(['unplugged', 'ok']);
});

it('refuses a second flash while one runs', async () => {
  const t = setup();
  const first = t.ctrl.install(t.target, { name: 'echo.hex', image, arm3r: false });
  await expect(t.ctrl.install(t.target, { name: 'again.hex', image, arm3r: false })).rejects.toThrow(
    'A flash is already running',
  );
  expect((await t.bench.settle(first, 60_000)).ok).toBe(true);
});

it('a port that cannot reset the board: the flasher’s note is on the states a view shows, to the end', async () => {
  const t = setup();
  const target: FlashTarget = {
    ...t.target,
    reset: () => Promise.reject(new Error('Inappropriate ioctl for device')),
  };
  await t.bench.settle(t.ctrl.install(target, { name: 'echo.hex', image, arm3r: false }), 60_000);
  const note =
    /^The port cannot reset the board \(Inappropriate ioctl for device\); carrying on without resets/;
  expect(t.states.some((s) => s.kind === 'running' && note.test(s.notice ?? ''))).toBe(true);
  const end = t.ctrl.state;
  expect(end.kind === 'done' || end.kind === 'failed').toBe(true);
  expect(end.kind !== 'idle' && end.notice).toMatch(note);
});
