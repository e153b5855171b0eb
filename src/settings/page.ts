/**
 * The page's state to settings and back: what the Settings panel saves, exports and shares, and
 * what it applies from storage, a file, a share link or an example. DOM-free: it reads the few
 * fields of the App state it needs and calls the App's own setters, so the panel holds no mapping.
 *
 * The move is the App's {@link MoveRequest} as it is (src/app/move.ts), with where it goes (start,
 * target, elbow, via points) beside it: nothing is renamed or re-defaulted on the way.
 */
import type { ArmModel, JointVector, Pose } from '../arm';
import type { ElbowPreference } from '../kinematics/elbow';
import type { Program } from '../program/types';
import type { FontId } from '../writing/font';
import type { MoveRequest } from '../app/move';
import type { PlannedMove } from '../app/plan';
import { presetIdOf, type Settings } from './schema';

/** The part of the App state that the settings hold. */
export interface SettingsState {
  readonly arm: ArmModel;
  /** Where the arm is (rad). */
  readonly q: JointVector;
  readonly target: Pose;
  readonly elbow: ElbowPreference;
  /** The trajectory panel's move request. */
  readonly settings: MoveRequest;
  readonly vias: readonly Pose[];
  readonly program: Program;
  readonly writingFont: FontId;
  /** The planned move: its start is the move's start, and a via plan means through the vias. */
  readonly plan: Pick<PlannedMove, 'from' | 'space'> | null;
}

/** What the page holds now, as settings: the arm and the move it would plan. */
export function toSettings(s: SettingsState): Settings {
  return {
    preset: presetIdOf(s.arm),
    arm: s.arm,
    move: {
      ...s.settings,
      start: s.plan?.from ?? s.q,
      target: s.target,
      elbow: s.elbow,
      vias: s.vias,
      throughVias: s.plan?.space === 'via' && s.vias.length > 0,
    },
    program: s.program,
    writing: { font: s.writingFont },
  };
}

/** The App's setters that applying settings calls (web/state/app.ts implements them). */
/** `M` is the planned move's shape (the page's are in columns); applying only hands it back. */
export interface SettingsSink<M = unknown> {
  readonly state: SettingsState;
  /** Non-null when an arm is connected (a start pose is driven to only then). */
  readonly connection: unknown;
  setArm(arm: ArmModel): void;
  setProgram(program: Program): void;
  setWritingFont(font: FontId): void;
  setElbow(elbow: ElbowPreference): void;
  setSettings(patch: Partial<MoveRequest>): void;
  setVias(vias: readonly Pose[]): void;
  setTarget(target: Pose): unknown;
  /** Plans a joint move from where the arm is to q and shows it (planned off the main thread). */
  planJoints(
    q: JointVector,
    settings: MoveRequest,
  ): Promise<{ readonly ok: true; readonly move: M } | { readonly ok: false }>;
  /** Shows this move (a newer plan still being made is then not shown) so that play() plays it. */
  setPlan(move: M): void;
  play(): Promise<unknown>;
  planVias(): Promise<unknown>;
  /** Resolves once the plan asked for last is shown. */
  planned(): Promise<void>;
}

/**
 * Applies settings to the app: arm, then the move's request and target (which re-plans the
 * preview). With `driveToStart`, a move's start pose is driven to first when the arm is elsewhere
 * (as fast as the servos allow, a quintic in joint space).
 */
export async function applySettings<M>(
  app: SettingsSink<M>,
  st: Settings,
  driveToStart: boolean,
): Promise<void> {
  if (app.state.arm !== st.arm) app.setArm(st.arm);
  // Settings without a program (older files, links without one) leave the program as it is.
  if (st.program) app.setProgram(st.program);
  // Likewise the Writing panel's font: settings that name none (older ones) leave it as it is.
  if (st.writing) app.setWritingFont(st.writing.font);
  const m = st.move;
  if (!m) return;
  if (app.state.elbow !== m.elbow) app.setElbow(m.elbow);
  const { start, target, elbow: _elbow, vias, throughVias, ...request } = m;
  // The page keeps its own stream period: the settings carry none of their own (PAGE_PERIOD_S).
  app.setSettings({ ...request, periodS: app.state.settings.periodS });
  app.setVias(vias);
  if (driveToStart && start && app.connection) {
    const far = start.some((v, j) => Math.abs(v - app.state.q[j]!) > 1e-4);
    if (far) {
      const r = await app.planJoints(start, { ...app.state.settings, profile: 'quintic', duration: 'auto' });
      // Shown again: a preview asked for meanwhile (the page's first, when the arm connects) may
      // have taken its place, and the drive to the start is what must play.
      if (r.ok) {
        app.setPlan(r.move);
        await app.play();
      }
    }
  }
  app.setTarget(target);
  if (throughVias && vias.length > 0) await app.planVias();
  // Resolved once the move these settings describe is shown (it is planned in a worker).
  await app.planned();
}
