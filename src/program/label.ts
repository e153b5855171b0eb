/** A step in the page's words ("Move to (12, 10, 90°)"), for lists, progress and messages. */
import type { PagePose, Step } from './types';

const fmt = (v: number) => String(Math.round(v * 100) / 100);
const poseText = (p: PagePose) => `(${fmt(p.x)}, ${fmt(p.y)}, ${fmt(p.phi)}°)`;

/** A short description of a step in the page's words. */
export function stepLabel(s: Step): string {
  switch (s.kind) {
    case 'move':
      return `Move to ${poseText(s.pose)}`;
    case 'line':
      return `Line to ${poseText(s.pose)}`;
    case 'joints':
      return `Joints to (${s.q.map(fmt).join('°, ')}°)`;
    case 'via':
      return `Via ${s.points.length} point${s.points.length === 1 ? '' : 's'} to ${poseText(s.points[s.points.length - 1]!)}`;
    case 'pen':
      return `Pen ${s.pen}`;
    case 'wait':
      return `Wait ${fmt(s.seconds)} s`;
    case 'write':
      return `Write “${s.text.length > 24 ? `${s.text.slice(0, 23)}…` : s.text}”`;
    case 'home':
      return 'Home';
  }
}
