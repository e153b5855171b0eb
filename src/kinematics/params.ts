/**
 * The numbers of a chain that the kinematics read (link lengths, joint ranges), validated once per
 * chain object and resolved into one Float64Array: a chain without limits gets the range
 * (-inf, inf) for every joint, so the IK treats a free joint and a limited one alike.
 * Like {@link ensureChain}, it treats chains as immutable: mutating one after first use is not seen.
 */
import type { Chain } from '../arm/model';
import { ensureChain } from '../arm/validate';

/** Layout: [0..2] links a1, a2, a3 (cm); [3 + 2j], [4 + 2j] min and max of joint j (rad). */
export type ChainParams = Float64Array;

/**
 * The numbers of every chain seen, keyed by the chain object: a memo of a pure function of an
 * immutable object, so no caller can tell it is there (a weak map: a chain no longer used is
 * collected with its numbers). It is the only state here: no "last chain" is remembered.
 */
const cache = new WeakMap<Chain, ChainParams>();

/** The validated numbers of `chain` (see {@link ChainParams}). @throws InputError on an invalid chain. */
export function chainParams(chain: Chain): ChainParams {
  let p = cache.get(chain);
  if (p === undefined) {
    ensureChain(chain);
    const [a1, a2, a3] = chain.links;
    const r = chain.limits;
    p = r
      ? Float64Array.of(a1, a2, a3, r[0][0], r[0][1], r[1][0], r[1][1], r[2][0], r[2][1])
      : Float64Array.of(a1, a2, a3, -Infinity, Infinity, -Infinity, Infinity, -Infinity, Infinity);
    cache.set(chain, p);
  }
  return p;
}
