/**
 * `window.__arm3rVirtual`, the Virtual Arduino's hook for the e2e tests (installed only in the
 * e2e build, see ./index.ts): read-only figures, the cable and reset button, and noise on the
 * wire. The noise is a fault-injecting transport (test-support/virtual-arduino/fault-transport.ts)
 * put into the board's `wrapTransport` seam, clean (rate 0) until a test calls setNoise().
 */
import {
  faultyTransport,
  type FaultSettings,
  type FaultStats,
} from '../../test-support/virtual-arduino/fault-transport';
import type { VirtualArduino } from '../connection/virtual-arduino';

declare global {
  interface Window {
    __arm3rVirtual?: unknown;
  }
}

export function installVirtualArduinoHook(board: VirtualArduino): void {
  const noise: FaultSettings = { rate: 0 };
  let stats: FaultStats | null = null;
  let seed = 1;
  board.wrapTransport = (raw) => {
    const t = faultyTransport(raw, noise, seed++);
    stats = t.stats;
    return t;
  };
  window.__arm3rVirtual = Object.freeze({
    telemetry: () => board.telemetry,
    timings: () => board.timings,
    unplug: () => board.unplug(),
    kill: () => board.kill(),
    pressReset: () => board.pressReset(),
    setNoise: (rate: number, direction: 'both' | 'to-board' | 'to-host' = 'both') => {
      noise.rate = rate;
      noise.direction = direction;
    },
    noiseStats: () => (stats ? { ...stats } : null),
  });
}
