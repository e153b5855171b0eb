/**
 * A SerialLinkConnection on the real Arm3R firmware (firmware-link.ts), on the board's simulated
 * clock, and a plan to stream, for the Node tests of src/link.
 */
import type { MotionPlan } from '../../src/connection/types';
import { SerialLinkConnection, type SerialLinkOptions } from '../../src/link/connection';
import type { SessionOptions } from '../../src/link/session';
import { buildFirmware } from '../../tools/firmware-image';
import { firmwareLink, type FirmwareLink, type FirmwareLinkOptions } from './firmware-link';

export const D = Math.PI / 180;

let hex: string | null = null;
/** The firmware's image, built from firmware/ once per test file (make -C firmware). */
export function firmwareHex(): string {
  hex ??= buildFirmware();
  return hex;
}

/** A connection to the board at the end of `link`, on its clock. */
export function connection(
  link: FirmwareLink,
  session: Omit<SessionOptions, 'clock'> = {},
  more: Partial<SerialLinkOptions> = {},
): SerialLinkConnection {
  return new SerialLinkConnection({
    kind: 'webserial',
    label: 'Test board',
    openTransport: async () => link.transport,
    session: { clock: link.clock, ...session },
    ...more,
  });
}

/** A board with the real firmware and a connection to it, opened (its banner awaited on its clock). */
export async function opened(
  options: FirmwareLinkOptions = {},
  session: Omit<SessionOptions, 'clock'> = {},
  more: Partial<SerialLinkOptions> = {},
) {
  const link = firmwareLink(firmwareHex(), options);
  const c = connection(link, session, more);
  await link.settle(c.open(), 10_000);
  return { link, c };
}

/** A plan from the board's start pose (90, -90, 90) deg, sweeping every joint, at period s. */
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
