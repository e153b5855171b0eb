/**
 * The numbers of an arm model that the hot paths read (link lengths, joint limits), validated once
 * per arm object and copied into one Float64Array. Presets are deeply frozen, and V8 reads numbers
 * out of frozen arrays several times slower than out of a typed array (about 15 ns per limit pair
 * against 2 ns on Node 20), so FK and IK read this copy instead of `arm.links` / `arm.limits`.
 * Like {@link ensureArm}, it treats models as immutable: mutating one after first use is not seen.
 */
import type { ArmModel } from '../arm/model';
import { ensureArm } from '../arm/validate';

/** Layout: [0..2] links a1, a2, a3 (cm); [3 + 2j], [4 + 2j] min and max of joint j (rad). */
export type ArmParams = Float64Array;

const cache = new WeakMap<ArmModel, ArmParams>();
let lastArm: unknown = cache; // a sentinel no caller can pass
let lastParams: ArmParams = new Float64Array(9);

/** The validated numbers of `arm` (see {@link ArmParams}). @throws InputError on an invalid arm. */
export function armParams(arm: ArmModel): ArmParams {
  if (arm === lastArm) return lastParams;
  return armParamsSlow(arm);
}

function armParamsSlow(arm: ArmModel): ArmParams {
  ensureArm(arm);
  let p = cache.get(arm);
  if (p === undefined) {
    const [a1, a2, a3] = arm.links;
    const [r0, r1, r2] = arm.limits;
    p = Float64Array.of(a1, a2, a3, r0[0], r0[1], r1[0], r1[1], r2[0], r2[1]);
    cache.set(arm, p);
  }
  lastArm = arm;
  lastParams = p;
  return p;
}
