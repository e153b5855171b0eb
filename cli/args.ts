/**
 * Parsers for the command line's values, each refusing a bad one with what was wrong and what is
 * allowed (commander prints "option '--to <x,y,phi>' argument '12,10' is invalid." before the
 * reason). Units as the page shows them: cm and degrees, seconds.
 */
import { InvalidArgumentError } from 'commander';
import { PRESET_IDS, type ArmModel } from '../src/arm';
import { MAX_DURATION_S } from '../src/trajectory/bounds';

/** A value on the command line is at most this long (every input is bounded). */
export const MAX_ARG_CHARS = 200;

/** Positions the command line accepts, cm; the arm's reach is checked by the planner. */
export const MAX_ABS_CM = 1000;
/** Angles, degrees. */
export const MAX_ABS_DEG = 720;

function bounded(raw: string): string {
  if (raw.length > MAX_ARG_CHARS)
    throw new InvalidArgumentError(
      `It is ${raw.length} characters long; at most ${MAX_ARG_CHARS} are allowed.`,
    );
  return raw.trim();
}

/** A finite number from text ("12", "-3.5", "1e-2"), or null. */
function numberOf(text: string): number | null {
  if (!/^[+-]?(\d+\.?\d*|\.\d+)(e[+-]?\d+)?$/i.test(text)) return null;
  const v = Number(text);
  return Number.isFinite(v) ? v : null;
}

/** A pen pose `x,y,phi`: x and y in cm, phi in degrees. */
export function parsePose(raw: string): { x: number; y: number; phi: number } {
  const parts = bounded(raw).split(',');
  if (parts.length !== 3)
    throw new InvalidArgumentError(
      'A pose is three numbers x,y,phi (x and y in cm, phi in degrees), e.g. 12,10,90.',
    );
  const [x, y, phi] = parts.map((p) => numberOf(p.trim())) as [number | null, number | null, number | null];
  if (x === null || y === null || phi === null)
    throw new InvalidArgumentError(
      'Each of x,y,phi must be a number (x and y in cm, phi in degrees), e.g. 12,10,90.',
    );
  if (Math.abs(x) > MAX_ABS_CM || Math.abs(y) > MAX_ABS_CM)
    throw new InvalidArgumentError(`x and y must be from -${MAX_ABS_CM} to ${MAX_ABS_CM} cm.`);
  if (Math.abs(phi) > MAX_ABS_DEG)
    throw new InvalidArgumentError(`phi must be from -${MAX_ABS_DEG} to ${MAX_ABS_DEG} degrees.`);
  return { x, y, phi };
}

/** Joint angles `q1,q2,q3` in degrees, as the page's joint boxes show them; the arm's ranges are checked later (start.ts). */
export function parseJointsDeg(raw: string): [number, number, number] {
  const parts = bounded(raw).split(',');
  if (parts.length !== 3)
    throw new InvalidArgumentError('Joint angles are three numbers q1,q2,q3 in degrees, e.g. 90,-90,90.');
  const q = parts.map((p) => numberOf(p.trim()));
  if (q.some((v) => v === null))
    throw new InvalidArgumentError('Each of q1,q2,q3 must be a number of degrees, e.g. 90,-90,90.');
  if (q.some((v) => Math.abs(v!) > MAX_ABS_DEG))
    throw new InvalidArgumentError(
      `Each joint angle must be from -${MAX_ABS_DEG} to ${MAX_ABS_DEG} degrees.`,
    );
  return q as [number, number, number];
}

/** A number within [min, max] (inclusive), in `unit`. */
export function numberIn(min: number, max: number, unit: string): (raw: string) => number {
  return (raw) => {
    const v = numberOf(bounded(raw));
    if (v === null || v < min || v > max)
      throw new InvalidArgumentError(`It must be a number from ${min} to ${max}${unit ? ` ${unit}` : ''}.`);
    return v;
  };
}

/** A duration in seconds, or `auto` (as fast as the servos allow). */
export function parseDuration(raw: string): number | 'auto' {
  const t = bounded(raw);
  if (t === 'auto') return 'auto';
  const v = numberOf(t);
  if (v === null || v <= 0 || v > MAX_DURATION_S)
    throw new InvalidArgumentError(
      `It must be a number of seconds above 0 and at most ${MAX_DURATION_S}, or auto (as fast as the servos allow).`,
    );
  return v;
}

export const ARM_IDS = Object.keys(PRESET_IDS) as (keyof typeof PRESET_IDS)[];

/** The arm model of a preset id (the choices are checked by commander). */
export const armOf = (id: string): ArmModel => PRESET_IDS[id as keyof typeof PRESET_IDS];
