/**
 * Small checking helpers shared by the settings file reader and the share-link decoder.
 *
 * Everything that arrives from outside the page (localStorage, a JSON file, a URL) is untrusted.
 * These helpers never echo an arbitrary string back into a message: values are quoted by
 * src/quote.ts's describe (the one quoting helper of settings and programs), which quotes a string
 * only when it is short and made of harmless characters. Messages say which field, what it was and
 * what is allowed.
 */
import { charName, describe, firstDisallowedChar } from '../quote';

export { describe, charName, firstDisallowedChar };

/** Collected problems of one validation pass, each "field: what was wrong, what is allowed". */
export class Problems {
  readonly list: string[] = [];
  add(message: string): void {
    // A hostile document could make thousands of problems; a few tell the user enough.
    if (this.list.length < MAX_PROBLEMS) this.list.push(message);
    else if (this.list.length === MAX_PROBLEMS) this.list.push('... and more problems (not listed)');
  }
  get ok(): boolean {
    return this.list.length === 0;
  }
}

export const MAX_PROBLEMS = 12;

/** Keys that must never be used to build objects from untrusted input. */
const POISON_KEYS = new Set(['__proto__', 'constructor', 'prototype']);

export function isPoisonKey(key: string): boolean {
  return POISON_KEYS.has(key);
}

/** A plain JSON object (not an array, not null). */
export function isRecord(v: unknown): v is Record<string, unknown> {
  return typeof v === 'object' && v !== null && !Array.isArray(v);
}

/**
 * Reads an object's own fields, refusing unknown (and prototype-polluting) keys. Returns a getter
 * that only ever looks at own properties, so "constructor" or "__proto__" never resolve to
 * inherited values.
 */
export function ownFields(
  obj: Record<string, unknown>,
  path: string,
  allowed: readonly string[],
  problems: Problems,
): (key: string) => unknown {
  for (const key of Object.keys(obj)) {
    if (isPoisonKey(key)) problems.add(`${path} has a key ${describe(key)}, which is never allowed`);
    else if (!allowed.includes(key))
      problems.add(`${path} has an unknown field ${describe(key)}; allowed fields are ${allowed.join(', ')}`);
  }
  return (key) => (Object.prototype.hasOwnProperty.call(obj, key) ? obj[key] : undefined);
}

/** A range rule for one number: bounds are inclusive unless marked exclusive. */
export interface NumberRule {
  readonly min: number;
  readonly max: number;
  readonly minExclusive?: boolean;
  readonly unit: string;
  /** What the number is, for messages ("a link length"). */
  readonly what: string;
}

function unitSuffix(unit: string): string {
  return unit === '' ? '' : ` ${unit}`;
}

/** "a link length between 0 (exclusive) and 200 cm". */
export function allowedText(rule: NumberRule): string {
  const lo = rule.minExclusive ? `more than ${rule.min}` : `at least ${rule.min}`;
  return `${rule.what} ${lo} and at most ${rule.max}${unitSuffix(rule.unit)}`;
}

/** Checks a value is a finite number within the rule; adds a problem and returns undefined if not. */
export function checkNumber(
  value: unknown,
  path: string,
  rule: NumberRule,
  problems: Problems,
): number | undefined {
  if (typeof value !== 'number' || !Number.isFinite(value)) {
    problems.add(`${path} must be ${allowedText(rule)}; got ${describe(value)}`);
    return undefined;
  }
  // A bound written in degrees and read back through radians can land one rounding step outside
  // (360 deg -> rad -> deg); such a value is taken as the bound itself.
  const slack = (b: number) => 1e-9 * Math.max(1, Math.abs(b));
  if (value > rule.max && value - rule.max <= slack(rule.max)) return rule.max;
  if (!rule.minExclusive && value < rule.min && rule.min - value <= slack(rule.min)) return rule.min;
  const low = rule.minExclusive ? value <= rule.min : value < rule.min;
  if (low || value > rule.max) {
    problems.add(`${path} must be ${allowedText(rule)}; got ${describe(value)}`);
    return undefined;
  }
  return Object.is(value, -0) ? 0 : value;
}

/** Checks a list of exactly `n` numbers, each within the rule. */
export function checkNumbers(
  value: unknown,
  path: string,
  n: number,
  rule: NumberRule,
  problems: Problems,
): number[] | undefined {
  if (!Array.isArray(value) || value.length !== n) {
    problems.add(
      `${path} must be a list of ${n} numbers (${rule.what}, ${rule.unit}); got ${describe(value)}`,
    );
    return undefined;
  }
  const out: number[] = [];
  let ok = true;
  value.forEach((v, i) => {
    const x = checkNumber(v, `${path}[${i}]`, rule, problems);
    if (x === undefined) ok = false;
    else out.push(x);
  });
  return ok ? out : undefined;
}

/** Checks a value is one of a fixed set of words. */
export function checkChoice<T extends string>(
  value: unknown,
  path: string,
  choices: readonly T[],
  problems: Problems,
): T | undefined {
  if (typeof value === 'string' && (choices as readonly string[]).includes(value)) return value as T;
  problems.add(`${path} must be one of ${choices.join(', ')}; got ${describe(value)}`);
  return undefined;
}

/** Letters and digits of any script, spaces and a little punctuation: never markup. */
const NAME_CHAR = /[\p{L}\p{N} .,_()'/+-]/u;
export const MAX_NAME_LENGTH = 40;

/** Checks a display name: 1..40 characters of letters, digits, spaces and . , _ ( ) ' / + -. */
export function checkName(value: unknown, path: string, problems: Problems): string | undefined {
  const allowed = `letters, digits, spaces and . , _ ( ) ' / + - (1 to ${MAX_NAME_LENGTH} characters)`;
  if (typeof value !== 'string' || value.trim() === '') {
    problems.add(`${path} must be a name of ${allowed}; got ${describe(value)}`);
    return undefined;
  }
  if ([...value].length > MAX_NAME_LENGTH) {
    problems.add(`${path} must be a name of ${allowed}; got ${describe(value)}`);
    return undefined;
  }
  const bad = firstDisallowedChar(value, NAME_CHAR);
  if (bad !== null) {
    problems.add(`${path} contains ${charName(bad)}, which is not allowed; use ${allowed}`);
    return undefined;
  }
  return value.trim();
}
