/** How the command line writes angles and poses: as the page shows them (degrees, cm). */
import { toDeg, type JointVector, type Pose } from '../src/arm';

const round = (v: number, digits: number) => {
  const r = Number(v.toFixed(digits));
  return Object.is(r, -0) ? 0 : r;
};

/** "θ1 = 77.5°, θ2 = -84.8°, θ3 = 97.3°" (0.1°: the wire carries 0.01°). */
export function jointsText(q: JointVector, digits = 2): string {
  return q.map((v, j) => `θ${j + 1} = ${round(toDeg(v), digits)}°`).join(', ');
}

/** "(12, 10, 90°)": x and y in cm, φ in degrees. */
export function poseText(p: Pose, digits = 2): string {
  return `(${round(p.x, digits)} cm, ${round(p.y, digits)} cm, ${round(toDeg(p.phi), digits)}°)`;
}

export const pct = (share: number) => `${Math.round(share * 100)}%`;
