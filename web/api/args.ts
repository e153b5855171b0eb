/**
 * Checking what a script hands `window.arm3r`: each call's arguments become a program step
 * (src/program's format, validated as a program file is: bounded, finite, messages naming the
 * field and what is allowed), prefixed with the call's name ("moveTo: x must be a number of cm
 * from -1000 to 1000, got \"12cm\"").
 */
import { describeValue } from '../../src/errors';
import type { Step } from '../../src/program/types';
import { parseStep } from '../../src/program/validate';

/** A bad argument: the promise of the call rejects with it before anything moves. */
export class ApiArgumentError extends Error {
  override readonly name = 'ApiArgumentError';
}

export function isRecord(v: unknown): v is Record<string, unknown> {
  return typeof v === 'object' && v !== null && !Array.isArray(v);
}

/** A call's options object: undefined (none) or an object with only these fields. */
export function options(call: string, v: unknown, allowed: readonly string[]): Record<string, unknown> {
  if (v === undefined) return {};
  if (!isRecord(v))
    throw new ApiArgumentError(
      `${call}: options must be an object { ${allowed.join(', ')} }, got ${describeValue(v)}`,
    );
  for (const k of Object.keys(v))
    if (!allowed.includes(k))
      throw new ApiArgumentError(
        `${call}: options has an unknown field “${k.slice(0, 40)}”; allowed: ${allowed.join(', ')}`,
      );
  return v;
}

/** The step a call makes, checked: its fields first, then the call's options. */
export function step(
  call: string,
  fields: Record<string, unknown>,
  opts: Record<string, unknown> = {},
): Step {
  const r = parseStep({ ...opts, ...fields });
  if (!r.ok) throw new ApiArgumentError(`${call}: ${r.message}`);
  return r.step;
}

export const TIMING = ['profile', 'duration'] as const;
export const MOVE = ['elbow', ...TIMING] as const;
export const VIA = ['space', ...MOVE] as const;
export const WRITE = ['x', 'y', 'height', 'font'] as const;
