/**
 * Sessions with the Arm3R firmware on an ArmRig, for the firmware-in-the-loop tests and the
 * figures in bench/: boot to a ready link, wait for pulses to settle, and the pulse widths
 * docs/protocol.md's calibration formula predicts (computed here from the document, not taken
 * from the firmware, so a test compares the two).
 */
import { FirmwareHost, type Reply } from './firmware-host';
import { ArmRig, type RigOptions } from '../../src/virtual-arduino/rig';

/** Protocol 5.4 defaults (MG995). */
export const DEFAULT_CAL = [
  { offset: 9000, dir: 1, uspd: 1000, center: 1500, table: [0, 0, 0, 0, 0, 0, 0] },
  { offset: -9000, dir: -1, uspd: 1000, center: 1500, table: [0, 0, 0, 0, 0, 0, 0] },
  { offset: 9000, dir: 1, uspd: 1000, center: 1500, table: [0, 0, 0, 0, 0, 0, 0] },
];
export type Cal = (typeof DEFAULT_CAL)[number];

/** docs/protocol.md 5.4: joint angle (0.01 deg) -> pulse width, on the 0.5 us timer grid. */
export function expectedUs(theta: number, cal: Cal): number {
  const u = cal.dir * (theta / 100 - cal.offset / 100);
  const pts = [-90, -60, -30, 0, 30, 60, 90];
  let corr: number;
  if (u <= -90) corr = cal.table[0]!;
  else if (u >= 90) corr = cal.table[6]!;
  else {
    const k = Math.min(5, Math.floor((u + 90) / 30));
    corr = cal.table[k]! + ((cal.table[k + 1]! - cal.table[k]!) * (u - pts[k]!)) / 30;
  }
  const us = Math.min(2500, Math.max(500, cal.center + (cal.uspd / 100) * u + corr));
  return Math.round(2 * us) / 2;
}

export interface Board {
  rig: ArmRig;
  host: FirmwareHost;
  banner: Reply;
}

/** Powers the board up, waits for the banner and its settings message, opens the sequence (N0). */
export function boot(hex: string, options: RigOptions = {}): Board {
  const rig = new ArmRig(hex, { history: true, ...options });
  const host = new FirmwareHost(rig.vm);
  const banner = host.waitFor((r) => r.text.startsWith('Arm3R '), 3000);
  host.waitFor((r) => r.text.startsWith('[MSG:settings'), 100);
  host.ok('$I', 500);
  return { rig, host, banner };
}

/** Runs until every output's current pulse is `want` (+- tol us), for at most `maxMs`. */
export function settle(b: Board, want: (number | null)[], maxMs: number, tol = 2): void {
  const done = () =>
    b.rig.widthsUs().every((w, i) => want[i] === null || (w !== null && Math.abs(w - want[i]!) <= tol));
  if (!b.rig.vm.runUntil(done, maxMs, 16_000)) {
    throw new Error(
      `pulses ${JSON.stringify(b.rig.widthsUs())} did not reach ${JSON.stringify(want)} in ${maxMs} ms`,
    );
  }
  b.rig.vm.runMs(45); // two more frames, so "current" is a settled pulse
}

export const widths = (b: Board) => b.rig.widthsUs().map((w) => w ?? Number.NaN);
