/**
 * The 3D view, fetched after the page is ready: three.js is most of the page's JavaScript (about
 * 400 kB of 850 kB raw), and nothing the page needs to become usable waits on it (the top view,
 * the plots and every panel are drawn without it; a phone shows the top view first). The page
 * talks to this stand-in exactly as to View3D: it keeps the last arm, joints, target and paths it
 * was given and hands them to the real view when it has loaded, which then draws them.
 *
 * If the fetch fails (offline before the first visit finished, a blocked chunk), the 3D view says
 * so in its place and the rest of the page works on.
 */
import type { ArmModel, JointVector, Pose } from '../../src/arm';
import type { PathColumns } from './decimate';
import type { PathPoint, View3D } from './view3d';

export class LazyView3D {
  private view: View3D | null = null;
  private loading: Promise<void> | null = null;
  private arm: ArmModel | null = null;
  private joints: [JointVector, JointVector | null] | null = null;
  private target: [Pose | null, boolean] | null = null;
  private paths: [PathColumns, readonly PathPoint[]] | null = null;

  constructor(private readonly host: HTMLElement) {}

  /** Fetches three.js and builds the view (once); resolves when it is drawn or has failed. */
  load(): Promise<void> {
    return (this.loading ??= import('./view3d').then(
      ({ View3D }) => {
        const v = new View3D(this.host);
        if (this.arm) v.setArm(this.arm);
        if (this.joints) v.setJoints(...this.joints);
        if (this.target) v.setTarget(...this.target);
        if (this.paths) v.setPaths(...this.paths);
        this.view = v;
        return v.prewarm().catch(() => undefined);
      },
      () => {
        const p = document.createElement('p');
        p.className = 'msg msg-bad view3d-missing';
        p.textContent = 'The 3D view could not be loaded (reload the page when online); the top view works.';
        this.host.append(p);
      },
    ));
  }

  setArm(arm: ArmModel): void {
    this.arm = arm;
    this.view?.setArm(arm);
  }

  setJoints(followed: JointVector, commanded: JointVector | null): void {
    this.joints = [followed, commanded];
    this.view?.setJoints(followed, commanded);
  }

  setTarget(pose: Pose | null, reachable: boolean): void {
    this.target = [pose, reachable];
    this.view?.setTarget(pose, reachable);
  }

  setPaths(planned: PathColumns, traced: readonly PathPoint[]): void {
    this.paths = [planned, traced];
    this.view?.setPaths(planned, traced);
  }

  render(): boolean {
    return this.view?.render() ?? false;
  }
}
