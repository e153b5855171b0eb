/**
 * A pen job ends when the link reports the pen there and itself idle, not when the command was
 * acknowledged: a board runs the pen change as a setpoint of the pen's settle time and reports it
 * in a later status report; a script's `await arm3r.pen('down')` must find the pen down, and the
 * next stream must not be refused as "busy".
 */
import { describe, expect, it } from 'vitest';
import type { Connection, LinkStatus } from '../connection/types';
import { runAction } from './job-runner';

/** A link whose setPen resolves at once and whose status says the pen moved only on report(). */
function lagging(): { c: Connection; report: (s: Partial<LinkStatus>) => void } {
  let status: LinkStatus = {
    state: 'idle',
    commanded: [0, 0, 0],
    measured: [0, 0, 0],
    pen: 'up',
    queueFree: null,
    firmware: null,
    message: null,
  };
  const listeners = new Set<(s: LinkStatus) => void>();
  const c = {
    setPen: async () => {},
    status: () => status,
    subscribe: (l: (s: LinkStatus) => void) => {
      listeners.add(l);
      return () => listeners.delete(l);
    },
  } as unknown as Connection;
  const report = (patch: Partial<LinkStatus>) => {
    status = { ...status, ...patch };
    for (const l of [...listeners]) l(status);
  };
  return { c, report };
}

const flushAsync = () => new Promise<void>((r) => setTimeout(r, 0));

describe('runAction: pen', () => {
  it('ends when the link reports the pen down and the board idle again', async () => {
    const { c, report } = lagging();
    let ended: unknown = null;
    void runAction(c, { type: 'pen', pen: 'down' }, new AbortController().signal, () => {}).then(
      (e) => (ended = e),
    );
    await flushAsync();
    expect(ended).toBeNull();
    // The board runs the pen's settle time as a setpoint: down, but not idle yet.
    report({ pen: 'down', state: 'moving' });
    await flushAsync();
    expect(ended).toBeNull();
    report({ state: 'idle' });
    await flushAsync();
    expect(ended).toEqual({ completed: true, reason: null });
  });

  it('says why when the link stops before it reports the pen', async () => {
    const { c, report } = lagging();
    const end = runAction(c, { type: 'pen', pen: 'down' }, new AbortController().signal, () => {});
    await flushAsync();
    report({ state: 'stopped' });
    expect(await end).toEqual({ completed: false, reason: 'stopped (e-stop)' });
  });
});
