/**
 * Projector mode's read-out (web/panels/display.ts turns the mode on): where the pen is (forward
 * kinematics of the followed joint angles), the joint angles and the page's latest word, across the top of the stage in type a back row can read.
 *
 * The size rule: ISO 9241-3 asks for characters of at least 16 arcmin at the eye. From the back
 * of a classroom, six image heights H from the screen, that is a capital height of
 * 6 H tan(16') = 0.0279 H, 2.8% of the image height: 21.4 px at 768 lines, 30.2 px at 1080. A
 * system sans-serif's capitals are about 0.72 of its font size, so the band's font size is 4vh
 * (web/style.css): 30.7 px at 768 lines (capitals 22 px), 43.2 px at 1080 (capitals 31 px).
 * e2e/projector.spec.ts measures it at 1024x768 and 1920x1080.
 *
 * The panels stay the teacher's (at the laptop, arm's length from the screen); the band is the
 * class's. It repeats what the panels say, so it is hidden from screen readers.
 */
import { forward } from '../../src/kinematics';
import type { AppState } from '../state/app';

const R2D = 180 / Math.PI;
const deg = (rad: number) => `${(rad * R2D).toFixed(1)}°`;
const cm = (v: number) => v.toFixed(1);

/** The page's latest word for the class: an error, else why a plan failed, else what runs. */
export function readoutMessage(s: AppState): { text: string; tone: 'bad' | 'ok' | 'note' } {
  const err = s.errors[s.errors.length - 1];
  if (err) return { text: err, tone: 'bad' };
  if (!s.targetCheck.ok) return { text: s.targetCheck.message, tone: 'bad' };
  if (s.planMessage) return { text: s.planMessage, tone: 'bad' };
  const job = s.job;
  if (job && (job.phase === 'running' || job.phase === 'held')) {
    const pct = job.total > 0 ? Math.round((100 * job.done) / job.total) : 0;
    return { text: `${job.label}: ${job.phase === 'held' ? 'held' : `${pct}%`}`, tone: 'note' };
  }
  if (job?.message) return { text: job.message, tone: 'bad' };
  return { text: s.plan ? `Planned: ${s.plan.duration.toFixed(2)} s` : 'Ready.', tone: 'ok' };
}

export class StageReadout {
  private readonly pose: HTMLElement;
  private readonly joints: HTMLElement;
  private readonly message: HTMLElement;
  private last = '';

  constructor(host: HTMLElement) {
    host.classList.add('stage-readout');
    host.setAttribute('aria-hidden', 'true');
    this.pose = document.createElement('p');
    this.pose.id = 'readout-pose';
    this.joints = document.createElement('p');
    this.joints.id = 'readout-joints';
    this.message = document.createElement('p');
    this.message.id = 'readout-msg';
    host.replaceChildren(this.pose, this.joints, this.message);
  }

  /** Shows `s` (cheap when nothing it shows changed: one string compare). */
  update(s: AppState): void {
    const pen = forward(s.arm, s.q);
    const pose = `x ${cm(pen.x)}  y ${cm(pen.y)} cm  φ ${deg(pen.phi)}`;
    const joints = `θ ${s.q.map(deg).join('  ')}`;
    const m = readoutMessage(s);
    const key = `${pose}|${joints}|${m.tone}|${m.text}`;
    if (key === this.last) return;
    this.last = key;
    this.pose.textContent = pose;
    this.joints.textContent = joints;
    this.message.textContent = m.text;
    this.message.className = `readout-msg readout-${m.tone}`;
  }
}
