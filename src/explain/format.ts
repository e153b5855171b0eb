/** Number formatting for the worked equations: what a student would write when checking by hand. */
import { toDeg } from '../arm';

/** n to `digits` decimals with trailing zeros dropped; -0 as 0; "-" for a non-finite value. */
export function num(n: number, digits = 4): string {
  if (!Number.isFinite(n)) return '-';
  let s = n.toFixed(digits);
  if (s.includes('.')) s = s.replace(/0+$/, '').replace(/\.$/, '');
  if (s === '-0') s = '0';
  return s.startsWith('-') ? '−' + s.slice(1) : s;
}

/** A number inside a formula: negative values in parentheses, "(−3.7)". */
export function term(n: number, digits = 4): string {
  const s = num(n, digits);
  return s.startsWith('−') ? `(${s})` : s;
}

/** Radians shown in degrees, two decimals: "84.81°". */
export function degText(rad: number, digits = 2): string {
  return `${num(toDeg(rad), digits)}°`;
}

/** An angle inside a formula, in degrees, negative values in parentheses: "(−84.78°)". */
export function degTerm(rad: number, digits = 2): string {
  const s = degText(rad, digits);
  return s.startsWith('−') ? `(${s})` : s;
}
