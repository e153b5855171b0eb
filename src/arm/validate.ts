/**
 * Validation of arm models: every message names the field, what it was and what is allowed
 * ("links[2] must be a positive finite length in cm, got -1").
 */
import { InputError, describeValue } from '../errors';
import type { ArmModel, Chain, JointRange, JointRanges, Vec3 } from './model';
import { toDeg } from './units';
import { withinRange } from './limits';

export type ArmValidation = { ok: true; arm: ArmModel } | { ok: false; errors: string[] };

/**
 * Models already checked (by identity). Models are treated as immutable values, so these sets are
 * memos of a pure check, invisible to callers; no "last model" is remembered beside them.
 */
const validated = new WeakSet<object>();
/** Chains already checked (by identity), every checked arm among them. */
const validatedChains = new WeakSet<object>();

const isFiniteNumber = (v: unknown): v is number => typeof v === 'number' && Number.isFinite(v);

const fmtRad = (rad: number) => `${+rad.toPrecision(6)} rad (${+toDeg(rad).toFixed(2)} deg)`;

/**
 * The widest joint limit, rad: 10 turns either way of zero (20 pi, 3600 deg). A joint of this arm is
 * a servo: a hobby servo turns half a turn, a sail-winch servo up to about 6 turns, and a 10-turn
 * potentiometer is the widest position feedback a servo or winch commonly has. The bound also keeps
 * the arithmetic exact: a double's spacing at 20 pi is 7e-15 rad, so poses and plans there are as
 * exact as at 0 (at 1e9 rad it is 1.2e-7 rad, enough to put a plan's end centimetres off and break
 * its acceleration check several times over).
 */
export const MAX_JOINT_LIMIT_RAD = 20 * Math.PI;
const LIMIT_RANGE = `from -${+MAX_JOINT_LIMIT_RAD.toFixed(4)} to ${+MAX_JOINT_LIMIT_RAD.toFixed(4)} rad (10 turns either way, ±3600 deg)`;

function checkVec3(
  errors: string[],
  value: unknown,
  field: string,
  what: string,
  positive: boolean,
): Vec3 | null {
  if (!Array.isArray(value) && !ArrayBuffer.isView(value)) {
    errors.push(`${field} must be an array of 3 ${what}, got ${describeValue(value)}`);
    return null;
  }
  const arr = value as ArrayLike<unknown>;
  if (arr.length !== 3) {
    errors.push(`${field} must have exactly 3 entries (one per joint), got ${arr.length}`);
    return null;
  }
  let ok = true;
  for (let i = 0; i < 3; i++) {
    const v = arr[i];
    if (!isFiniteNumber(v) || (positive && v <= 0)) {
      errors.push(
        `${field}[${i}] must be a ${positive ? 'positive ' : ''}finite ${what}, got ${describeValue(v)}`,
      );
      ok = false;
    }
  }
  return ok ? ([arr[0], arr[1], arr[2]] as unknown as Vec3) : null;
}

/**
 * Checks `value` as 3 [min, max] pairs of finite radians within +-MAX_JOINT_LIMIT_RAD, min < max;
 * null (and errors) if not.
 */
function checkLimits(errors: string[], value: unknown): JointRanges | null {
  if (!Array.isArray(value)) {
    errors.push(`limits must be an array of 3 [min, max] pairs in radians, got ${describeValue(value)}`);
    return null;
  }
  if (value.length !== 3) {
    errors.push(`limits must have exactly 3 [min, max] pairs (one per joint), got ${value.length}`);
    return null;
  }
  const out: JointRange[] = [];
  for (let i = 0; i < 3; i++) {
    const r: unknown = value[i];
    if (!Array.isArray(r) || r.length !== 2) {
      errors.push(`limits[${i}] must be a [min, max] pair in radians, got ${describeValue(r)}`);
      continue;
    }
    const [lo, hi] = r as unknown[];
    let pairOk = true;
    for (const [k, v, what] of [
      [0, lo, 'min'],
      [1, hi, 'max'],
    ] as const) {
      if (!isFiniteNumber(v)) {
        errors.push(
          `limits[${i}][${k}] (${what}) must be a finite angle in radians, got ${describeValue(v)}`,
        );
        pairOk = false;
      } else if (Math.abs(v) > MAX_JOINT_LIMIT_RAD) {
        errors.push(`limits[${i}][${k}] (${what}) must be ${LIMIT_RANGE}, got ${+v.toPrecision(6)} rad`);
        pairOk = false;
      }
    }
    if (pairOk && !((lo as number) < (hi as number))) {
      errors.push(
        `limits[${i}] min must be less than max, got min = ${fmtRad(lo as number)}, max = ${fmtRad(hi as number)}`,
      );
      pairOk = false;
    }
    if (pairOk) out.push(Object.freeze([lo as number, hi as number] as const));
  }
  return out.length === 3 ? [out[0]!, out[1]!, out[2]!] : null;
}

export type ChainValidation = { ok: true; chain: Chain } | { ok: false; errors: string[] };

/**
 * Checks that `value` is a usable {@link Chain}: links three positive finite lengths (cm) and, when
 * given, limits three [min, max] pairs of finite radians with min < max, each within
 * +-{@link MAX_JOINT_LIMIT_RAD} (10 turns). Other fields are ignored.
 * Returns a frozen copy of the links and limits, or every problem found.
 */
export function validateChain(value: unknown): ChainValidation {
  if (typeof value !== 'object' || value === null || Array.isArray(value)) {
    return {
      ok: false,
      errors: [`chain must be an object { links: [a1, a2, a3] (cm), limits? }, got ${describeValue(value)}`],
    };
  }
  const m = value as Record<string, unknown>;
  const errors: string[] = [];
  const links = checkVec3(errors, m.links, 'links', 'length in cm', true);
  const limits = m.limits === undefined ? undefined : checkLimits(errors, m.limits);
  if (errors.length > 0 || !links || limits === null) return { ok: false, errors };
  const chain: Chain = Object.freeze(
    limits === undefined
      ? { links: Object.freeze(links) }
      : { links: Object.freeze(links), limits: Object.freeze(limits) },
  );
  validatedChains.add(chain);
  return { ok: true, chain };
}

/**
 * Checks that `model` is a usable {@link ArmModel}: a non-empty name; links, maxSpeed and maxAccel
 * (and maxJerk, when given) three positive finite numbers; limits three [min, max] pairs of finite radians with min < max,
 * each within +-{@link MAX_JOINT_LIMIT_RAD} (10 turns);
 * home three finite radians within the limits. Returns a frozen copy, or every problem found.
 */
export function validateArm(model: unknown): ArmValidation {
  const errors: string[] = [];
  if (typeof model !== 'object' || model === null || Array.isArray(model)) {
    return { ok: false, errors: [`arm model must be an object, got ${describeValue(model)}`] };
  }
  const m = model as Record<string, unknown>;
  if (typeof m.name !== 'string' || m.name.trim() === '') {
    errors.push(`name must be a non-empty string, got ${describeValue(m.name)}`);
  }
  const links = checkVec3(errors, m.links, 'links', 'length in cm', true);
  const maxSpeed = checkVec3(errors, m.maxSpeed, 'maxSpeed', 'speed in rad/s', true);
  const maxAccel = checkVec3(errors, m.maxAccel, 'maxAccel', 'acceleration in rad/s^2', true);
  // The jerk limit is optional (arms saved before it existed); when given, checked as the others.
  const maxJerk =
    m.maxJerk === undefined ? undefined : checkVec3(errors, m.maxJerk, 'maxJerk', 'jerk in rad/s^3', true);
  const home = checkVec3(errors, m.home, 'home', 'angle in radians', false);
  const limits = checkLimits(errors, m.limits);

  if (home && limits) {
    for (let i = 0; i < 3; i++) {
      const [lo, hi] = limits[i]!;
      const h = home[i]!;
      if (!withinRange(h, lo, hi)) {
        errors.push(
          `home[${i}] must lie within limits[${i}] = [${fmtRad(lo)}, ${fmtRad(hi)}], got ${fmtRad(h)}`,
        );
      }
    }
  }

  if (errors.length > 0 || !links || !maxSpeed || !maxAccel || maxJerk === null || !home || !limits)
    return { ok: false, errors };
  const arm: ArmModel = Object.freeze({
    name: m.name as string,
    links: Object.freeze(links),
    limits: Object.freeze(limits),
    maxSpeed: Object.freeze(maxSpeed),
    maxAccel: Object.freeze(maxAccel),
    ...(maxJerk ? { maxJerk: Object.freeze(maxJerk) } : {}),
    home: Object.freeze(home),
  });
  validated.add(arm);
  validatedChains.add(arm);
  return { ok: true, arm };
}

/** Like {@link validateArm} but returns the checked copy or throws an {@link InputError} listing every problem. */
export function assertArm(model: unknown): ArmModel {
  const v = validateArm(model);
  if (!v.ok) throw new InputError(v.errors, 'arm');
  return v.arm;
}

/**
 * Used by the kinematics entry points: checks `arm` once (results cached by object identity, so the
 * hot paths pay one WeakSet lookup) and throws an {@link InputError} if it is not a valid model.
 * Models must be treated as immutable: mutating one after first use is not detected.
 */
export function ensureArm(arm: ArmModel): ArmModel {
  // A WeakSet refuses a primitive key (it answers false), so null and numbers go on to validation.
  if (validated.has(arm)) return arm;
  const v = validateArm(arm);
  if (!v.ok) throw new InputError(v.errors, 'arm');
  validated.add(arm);
  validatedChains.add(arm);
  return arm;
}

/**
 * Used by the kinematics functions: checks `chain` once (cached by object identity, like
 * {@link ensureArm}) and throws an {@link InputError} naming every bad field if it is not a valid
 * {@link Chain}. Chains must be treated as immutable: mutating one after first use is not detected.
 */
export function ensureChain<C extends Chain>(chain: C): C {
  if (!validatedChains.has(chain)) {
    const v = validateChain(chain);
    if (!v.ok) throw new InputError(v.errors, 'chain');
    validatedChains.add(chain);
  }
  return chain;
}
