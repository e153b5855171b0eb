/**
 * A pen job ends when the link reports the pen there, not when the command was sent: a board
 * acknowledges the command first and reports the pen in its next status report, and a script's
 * `await arm3r.pen('down')` must find the pen down.
 */
import { describe, expect, it } from 'vitest';
import type { Connection, LinkStatus } from '../../src/connection/types';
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
  it('ends when the link reports the pen down', async () => {
    const { c, report } = lagging();
    let ended: unknown = null;
    void runAction(c, { type: 'pen', pen: 'down' }, new AbortController().signal, () => {}).then(
      (e) => (ended = e),
    );
    await flushAsync();
    expect(ended).toBeNull();
    report({ pen: 'down' });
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
