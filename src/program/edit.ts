/**
 * Editing a program as the Program panel does: add, replace, reorder, duplicate and delete steps.
 * Pure: each returns a new program (the one given is never changed), or the same one when the
 * edit is out of range. A program never grows past MAX_STEPS: adding to a full one is refused
 * with why.
 */
import type { Program, Step } from './types';
import { MAX_STEPS } from './validate';

export type EditResult =
  { readonly ok: true; readonly program: Program } | { readonly ok: false; readonly message: string };

const withSteps = (p: Program, steps: readonly Step[]): Program => ({ ...p, steps });

const full = (p: Program): EditResult | null =>
  p.steps.length >= MAX_STEPS
    ? {
        ok: false,
        message: `the program has ${p.steps.length} steps, the most it can hold; delete one first`,
      }
    : null;

/** Insert a step at `at` (0-based; default the end). */
export function insertStep(p: Program, step: Step, at = p.steps.length): EditResult {
  const refused = full(p);
  if (refused) return refused;
  const i = Math.max(0, Math.min(p.steps.length, Math.floor(at)));
  return { ok: true, program: withSteps(p, [...p.steps.slice(0, i), step, ...p.steps.slice(i)]) };
}

/** Replace step i. */
export function replaceStep(p: Program, i: number, step: Step): Program {
  if (!(i >= 0 && i < p.steps.length)) return p;
  return withSteps(
    p,
    p.steps.map((s, k) => (k === i ? step : s)),
  );
}

/** Swap step i with its neighbour (by = -1: up, +1: down). */
export function moveStep(p: Program, i: number, by: -1 | 1): Program {
  const j = i + by;
  if (!(i >= 0 && i < p.steps.length && j >= 0 && j < p.steps.length)) return p;
  const steps = [...p.steps];
  [steps[i], steps[j]] = [steps[j]!, steps[i]!];
  return withSteps(p, steps);
}

/** A copy of step i right after it. */
export function duplicateStep(p: Program, i: number): EditResult {
  if (!(i >= 0 && i < p.steps.length)) return { ok: true, program: p };
  return insertStep(p, p.steps[i]!, i + 1);
}

export function deleteStep(p: Program, i: number): Program {
  if (!(i >= 0 && i < p.steps.length)) return p;
  return withSteps(
    p,
    p.steps.filter((_, k) => k !== i),
  );
}
