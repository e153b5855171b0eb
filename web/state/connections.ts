/**
 * The connection menu's registry. Adding a link is one call:
 *
 *   registerConnection({ id: 'webserial', label: 'USB cable (Web Serial)',
 *     unavailable: () => ('serial' in navigator ? null : 'This browser has no Web Serial ...'),
 *     create: ({ arm }) => new WebSerialConnection({ arm }) });
 *
 * `unavailable` returns null when the link can be used here, or the reason it cannot (shown in the
 * menu instead of a broken option).
 */
import type { ArmModel } from '../../src/arm';
import type { Connection } from '../../src/connection/types';
import { SimulatedArm } from '../../src/connection/simulated';

export interface ConnectionContext {
  readonly arm: ArmModel;
}

export interface ConnectionEntry {
  readonly id: string;
  readonly label: string;
  /** null when usable in this browser, else the reason in plain words. */
  readonly unavailable?: () => string | null;
  readonly create: (ctx: ConnectionContext) => Connection;
}

const entries: ConnectionEntry[] = [];
const listeners = new Set<() => void>();

export function registerConnection(entry: ConnectionEntry): void {
  const i = entries.findIndex((e) => e.id === entry.id);
  if (i >= 0) entries[i] = entry;
  else entries.push(entry);
  for (const l of listeners) l();
}

export function connectionEntries(): readonly ConnectionEntry[] {
  return entries;
}

export function onConnectionsChanged(listener: () => void): () => void {
  listeners.add(listener);
  return () => listeners.delete(listener);
}

/** Whether this browser has the Web Serial API, and if not, why the serial link is missing. */
export function webSerialNote(): string | null {
  if (typeof navigator !== 'undefined' && 'serial' in navigator) return null;
  return 'This browser has no Web Serial API (Firefox and Safari do not ship it), so it cannot talk to the Arduino over USB; use Chrome or Edge for the real arm. The simulated arm works here.';
}

registerConnection({
  id: 'simulated',
  label: 'Simulated arm',
  create: ({ arm }) => new SimulatedArm({ arm }),
});
