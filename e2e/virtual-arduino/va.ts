/**
 * Helpers for the e2e tests against the Virtual Arduino (the real Arm3R firmware in avr8js in a
 * Web Worker): connect through the connection menu, read its test hook (window.__arm3rVirtual,
 * see web/connection/virtual-arduino.ts), and read what went over the wire from the serial
 * console's traffic (the page's own session).
 */
import { expect, type Page } from '@playwright/test';
import { openApp } from '../fixtures/app';
import type { BoardTelemetry } from '../../src/virtual-arduino/board';
import type { FaultStats } from '../../test-support/virtual-arduino/fault-transport';
import type { SpeedFigures } from '../../src/virtual-arduino/worker';

export interface VirtualHook {
  telemetry(): { board: BoardTelemetry; speed: SpeedFigures } | null;
  timings(): { fetchMs: number | null; bootMs: number | null; startMs: number | null };
  unplug(): void;
  kill(): void;
  pressReset(): void;
  setNoise(rate: number, direction?: 'both' | 'to-board' | 'to-host'): void;
  noiseStats(): FaultStats | null;
}

declare global {
  interface Window {
    __arm3rVirtual?: unknown;
  }
}

/** Calls a method of the page's Virtual Arduino hook. */
export function va<K extends keyof VirtualHook>(
  page: Page,
  method: K,
  ...args: Parameters<VirtualHook[K]>
): Promise<ReturnType<VirtualHook[K]>> {
  return page.evaluate(
    ([m, a]) => {
      const hook = window.__arm3rVirtual as Record<string, (...x: unknown[]) => unknown>;
      return hook[m as string]!(...(a as unknown[]));
    },
    [method, args] as const,
  ) as Promise<ReturnType<VirtualHook[K]>>;
}

/**
 * Records every line the page's link writes and receives (via the console's traffic feed is not
 * reachable from outside, so the test wraps the worker's postMessage instead): lines out and in.
 */
export async function recordWire(page: Page): Promise<void> {
  await page.addInitScript(() => {
    const w = window as unknown as { __vaWire: { out: string; in: string } };
    w.__vaWire = { out: '', in: '' };
    const post = Worker.prototype.postMessage;
    Worker.prototype.postMessage = function (this: Worker, m: unknown, t?: unknown) {
      const msg = m as { type?: string; bytes?: Uint8Array };
      if (msg?.type === 'write' && msg.bytes) w.__vaWire.out += String.fromCharCode(...msg.bytes);
      return (post as (m: unknown, t?: unknown) => void).call(this, m, t);
    } as typeof Worker.prototype.postMessage;
    const add = Worker.prototype.addEventListener;
    Worker.prototype.addEventListener = function (
      this: Worker,
      type: string,
      fn: EventListenerOrEventListenerObject,
      o?: boolean | AddEventListenerOptions,
    ) {
      if (type === 'message' && typeof fn === 'function') {
        const wrapped = (ev: Event) => {
          const d = (ev as MessageEvent).data as { type?: string; bytes?: Uint8Array };
          if (d?.type === 'data' && d.bytes) w.__vaWire.in += String.fromCharCode(...d.bytes);
          fn.call(this, ev);
        };
        return add.call(this, type, wrapped, o);
      }
      return add.call(this, type, fn, o);
    } as typeof Worker.prototype.addEventListener;
  });
}

export async function wire(page: Page): Promise<{ out: string; in: string }> {
  return page.evaluate(() => (window as unknown as { __vaWire: { out: string; in: string } }).__vaWire);
}

/** Host lines written (real-time bytes removed), split at line ends. */
export function outLines(out: string): string[] {
  return out
    .split('\n')
    .map((l) => l.replace(/^[?!~^]+/, '').replace(/[?!~^]+$/, ''))
    .filter((l) => /^N\d+ /.test(l));
}

/** The board's simulated time (s since power-on), from the worker's latest telemetry (10 Hz). */
export async function boardTimeS(page: Page): Promise<number> {
  return (await va(page, 'telemetry'))?.board.timeS ?? 0;
}

/**
 * Waits until `ms` of the board's time has passed: what the firmware does in that time (its
 * watchdog, a servo settling) then has happened however slowly the machine simulates it (at load
 * 4-5 on two cores the board ran at about 0.2x real time).
 */
export async function waitBoardMs(page: Page, ms: number): Promise<void> {
  const t0 = await boardTimeS(page);
  await expect
    .poll(async () => (await boardTimeS(page)) - t0, { timeout: 60_000 + 10 * ms })
    .toBeGreaterThanOrEqual(ms / 1000);
}

/** Opens the page and connects the Virtual Arduino from the connection menu. */
export async function connectVirtual(page: Page): Promise<{ problems: () => string[]; ms: number }> {
  await recordWire(page);
  const app = await openApp(page);
  const t0 = Date.now();
  await page.locator('#link-select').selectOption('virtual-arduino');
  await expect(page.locator('#serial-fw')).toHaveText('Arm3R 0.1.0 (protocol 1)', { timeout: 30_000 });
  await expect(page.locator('#link-state')).toHaveText('idle');
  return { ...app, ms: Date.now() - t0 };
}

/** Joint angles (degrees) the simulated servos' horns are at, from the worker's telemetry. */
export async function servoJointsDeg(page: Page): Promise<number[]> {
  const t = await va(page, 'telemetry');
  const u = t!.board.servoDeg;
  // Default calibration (docs/protocol.md 5.4): theta1 = 90 + u1, theta2 = -90 - u2, theta3 = 90 + u3.
  return [90 + u[0]!, -90 - u[1]!, 90 + u[2]!];
}
