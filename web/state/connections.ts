/**
 * The connection menu's entries. The page's list is written out once, in web/main.ts, and given
 * to the App; each link's module exports its entry:
 *
 *   export const webSerialEntry: ConnectionEntry = { id: 'webserial', label: 'USB cable (Web Serial)',
 *     unavailable: webSerialUnavailable, create: ({ arm }) => createWebSerialConnection(serialPorts, arm) };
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
  /**
   * True for a link to real hardware (the USB cable): a script (window.arm3r) may open it, or make
   * its first move on it, only with a person's gesture (web/api/gesture.ts). The simulated arm and
   * the Virtual Arduino move nothing real and need none.
   */
  readonly realArm?: boolean;
}

export const SIMULATED_ID = 'simulated';

/** The page's default link: a simulated arm, no hardware needed. */
export const simulatedEntry: ConnectionEntry = {
  id: SIMULATED_ID,
  label: 'Simulated arm',
  create: ({ arm }) => new SimulatedArm({ arm }),
};
