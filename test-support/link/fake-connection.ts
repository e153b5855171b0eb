/**
 * A SerialLinkConnection on the fake firmware (fake-link.ts) under vitest's fake timers, and a
 * plan to stream, for the Node tests of src/link.
 */
import type { Clock } from '../../src/clock';
import { vi } from 'vitest';
import type { MotionPlan } from '../../src/connection/types';
import { SerialLinkConnection, type SerialLinkOptions } from '../../src/link/connection';
import type { SessionOptions } from '../../src/link/session';
import { fakeLink, type FakeLink, type FakeLinkOptions } from './fake-link';

/** The session's clock on the (faked) global timers. */
export const timerClock: Clock = {
  now: () => Date.now(),
  setTimeout: (f: () => void, ms: number) => setTimeout(f, ms),
  clearTimeout: (h: unknown) => clearTimeout(h as never),
};

export const D = Math.PI / 180;

export function connection(
  link: FakeLink,
  session: Omit<SessionOptions, 'clock'> = {},
  more: Partial<SerialLinkOptions> = {},
): SerialLinkConnection {
  return new SerialLinkConnection({
    kind: 'webserial',
    label: 'Test board',
    openTransport: async () => link.transport,
    session: { clock: timerClock, ...session },
    now: () => Date.now(),
    ...more,
  });
}

/** A fake board and a connection to it, opened (the banner awaited on the fake timers). */
export async function opened(
  options: FakeLinkOptions = {},
  session: Omit<SessionOptions, 'clock'> = {},
  more: Partial<SerialLinkOptions> = {},
) {
  const link = fakeLink(options);
  const c = connection(link, session, more);
  const p = c.open();
  await vi.advanceTimersByTimeAsync((options.bootloaderWaitMs ?? 0) + (options.bannerDelayMs ?? 300) + 100);
  await p;
  return { link, c };
}

/** A plan from home, sweeping every joint, at period ms. */
export function sweep(n: number, periodS = 0.02): MotionPlan {
  const setpoints = Array.from({ length: n }, (_, i) => {
    const u = Math.sin((Math.PI * i) / (n - 1)) ** 2;
    return {
      q: [(90 + 30 * u) * D, (-90 + 20 * u) * D, (90 - 25 * u) * D] as const,
      pen: (i > n / 2 ? 'down' : 'up') as 'up' | 'down',
    };
  });
  return { periodS, setpoints };
}
