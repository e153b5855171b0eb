/**
 * The page's one state store and the actions that change it. Views and panels read the store and
 * call actions; only this file talks to the Connection (through the interface, never knowing
 * which link it is). The maths is in src/: IK and planning come from src/app/plan.ts.
 */
import { PAPER, type ArmModel, type JointVector, type Pose } from '../../src/arm';
import { createStore, type Store } from '../../src/app/store';
import {
  DEFAULT_SETTINGS,
  planJointMove,
  planMove,
  sampleAt,
  toMotionPlan,
  type MoveSettings,
  type PathPoint,
  type PlannedMove,
  type PlanResult,
} from '../../src/app/plan';
import { planViaMove } from '../../src/app/via';
import { forwardInto, solve, type ElbowPreference } from '../../src/kinematics';
import type { Connection, LinkStatus } from '../../src/connection/types';
import { simulatedEntry, type ConnectionEntry } from './connections';

export type PlaybackState = 'idle' | 'playing' | 'paused';

export interface Playback {
  /** Trajectory time shown (s). */
  readonly t: number;
  readonly state: PlaybackState;
  /** Playback speed factor (1 = real time). */
  readonly speed: number;
}

export type TargetCheck =
  { readonly ok: true; readonly q: JointVector } | { readonly ok: false; readonly message: string };

export interface AppState {
  readonly arm: ArmModel;
  /** Id of the connection in use (see connections.ts). */
  readonly connectionId: string;
  readonly link: LinkStatus;
  /** Followed joint angles: where the arm is (measured), rad. */
  readonly q: JointVector;
  /** What the arm is told now (rad), or null when unknown. */
  readonly commanded: JointVector | null;
  /** The target pen pose (cm, rad) and whether/how it can be reached. */
  readonly target: Pose;
  readonly elbow: ElbowPreference;
  readonly targetCheck: TargetCheck;
  /** Trajectory panel settings. */
  readonly settings: MoveSettings;
  /** Via points (pen poses) of a multi-segment move. */
  readonly vias: readonly Pose[];
  /** The planned move (preview or about to play), or null. */
  readonly plan: PlannedMove | null;
  /** Why the last planning failed (plain words), or null. */
  readonly planMessage: string | null;
  readonly playback: Playback;
  /** Pen path (cm) followed during the last move. */
  readonly trace: readonly PathPoint[];
  /** Errors to show in the page (newest last). */
  readonly errors: readonly string[];
}

export interface PanelSpec {
  /** Unique id; the panel's element gets id `panel-${id}`. */
  readonly id: string;
  readonly title: string;
  readonly body: HTMLElement;
  /** Open at start (default true). */
  readonly open?: boolean;
  /** Position among the panels, ascending (pose 10, joints 20, trajectory 30, via 35). */
  readonly order?: number;
}

const DISCONNECTED: LinkStatus = {
  state: 'disconnected',
  commanded: null,
  measured: null,
  pen: 'up',
  queueFree: null,
  firmware: null,
  message: null,
};

const same = (a: JointVector, b: JointVector, tol = 1e-9) => a.every((v, i) => Math.abs(v - b[i]!) <= tol);
const MAX_TRACE = 6000;

export class App {
  readonly store: Store<AppState>;
  private connection_: Connection | null = null;
  private unsubscribeLink: (() => void) | null = null;
  private pendingStatus: LinkStatus | null = null;
  private trace: PathPoint[] = [];
  private traceDirty = false;
  private runId = 0;
  private playStartWall = 0;
  private playStartT = 0;
  private readonly panelHost: HTMLElement | null;
  private readonly fk = new Float64Array(3);
  /** The connection menu, in order (web/main.ts lists them). */
  readonly connections: readonly ConnectionEntry[];

  constructor(
    options: {
      arm?: ArmModel;
      panelHost?: HTMLElement | null;
      /** The links the page offers (default: the simulated arm only). */
      connections?: readonly ConnectionEntry[];
    } = {},
  ) {
    this.connections = options.connections ?? [simulatedEntry];
    const arm = options.arm ?? PAPER;
    const target: Pose = { x: 12, y: 10, phi: Math.PI / 2 };
    this.store = createStore<AppState>({
      arm,
      connectionId: '',
      link: DISCONNECTED,
      q: arm.home,
      commanded: null,
      target,
      elbow: 'nearest',
      targetCheck: this.check(arm, target, 'nearest', arm.home),
      settings: DEFAULT_SETTINGS,
      vias: [],
      plan: null,
      planMessage: null,
      playback: { t: 0, state: 'idle', speed: 1 },
      trace: [],
      errors: [],
    });
    this.panelHost = options.panelHost ?? null;
  }

  get state(): AppState {
    return this.store.get();
  }

  get connection(): Connection | null {
    return this.connection_;
  }

  // ---------------------------------------------------------------- panels

  /** Put a panel in the controls column (a <details> with the title as its summary). */
  mountPanel(spec: PanelSpec): HTMLDetailsElement {
    const details = document.createElement('details');
    details.className = 'panel';
    details.id = `panel-${spec.id}`;
    details.open = spec.open ?? true;
    details.dataset.order = String(spec.order ?? 100);
    const summary = document.createElement('summary');
    const h = document.createElement('h2');
    h.textContent = spec.title;
    summary.appendChild(h);
    spec.body.classList.add('panel-body');
    details.append(summary, spec.body);
    const host = this.panelHost;
    if (host) {
      const after = [...host.querySelectorAll<HTMLElement>(':scope > .panel')].find(
        (p) => Number(p.dataset.order) > (spec.order ?? 100),
      );
      host.insertBefore(details, after ?? null);
    }
    return details;
  }

  // ---------------------------------------------------------------- errors

  reportError(e: unknown): void {
    const msg = e instanceof Error ? e.message : String(e);
    this.store.set((s) => ({ errors: [...s.errors.slice(-4), msg] }));
  }

  dismissErrors(): void {
    this.store.set({ errors: [] });
  }

  // ---------------------------------------------------------------- connection

  /** Switch to the connection with this id (closing the current one) and open it. */
  async connect(id: string): Promise<void> {
    const entry = this.connections.find((e) => e.id === id);
    if (!entry) throw new Error(`no connection called “${id}”`);
    const why = entry.unavailable?.() ?? null;
    if (why) throw new Error(why);
    await this.disconnect();
    const c = entry.create({ arm: this.state.arm });
    this.connection_ = c;
    this.unsubscribeLink = c.subscribe((s) => this.onStatus(s));
    this.store.set({ connectionId: id });
    try {
      await c.open();
    } catch (e) {
      this.reportError(e);
    }
    this.onStatus(c.status());
    this.flush();
  }

  async disconnect(): Promise<void> {
    const c = this.connection_;
    if (!c) return;
    this.runId++;
    this.unsubscribeLink?.();
    this.unsubscribeLink = null;
    this.connection_ = null;
    await c.close();
    this.store.set((s) => ({
      link: DISCONNECTED,
      commanded: null,
      playback: { ...s.playback, state: 'idle' },
    }));
  }

  /** E-stop: never throws. */
  stop(): void {
    this.runId++;
    this.connection_?.stop();
    this.store.set((s) => ({ playback: { ...s.playback, state: 'idle' } }));
  }

  async clearFault(): Promise<void> {
    await this.connection_?.clearFault();
  }

  private onStatus(s: LinkStatus): void {
    const prev = this.pendingStatus ?? this.state.link;
    this.pendingStatus = s;
    if (s.measured) {
      const starting = s.state === 'moving' && prev.state !== 'moving' && prev.state !== 'hold';
      const ending = s.state === 'idle' && (prev.state === 'moving' || prev.state === 'hold');
      if (starting) this.trace = [];
      if (s.state === 'moving' || s.state === 'hold' || starting || ending) {
        forwardInto(this.state.arm, s.measured, this.fk);
        const last = this.trace[this.trace.length - 1];
        if (!last || Math.abs(last.x - this.fk[0]!) > 1e-4 || Math.abs(last.y - this.fk[1]!) > 1e-4) {
          if (this.trace.length < MAX_TRACE) this.trace.push({ x: this.fk[0]!, y: this.fk[1]! });
          this.traceDirty = true;
        }
      }
    }
  }

  /**
   * Once per frame: apply the latest link status, the trace and the playback clock to the store
   * (the link may report at 100 Hz; the page redraws at the display's rate).
   */
  tick(nowMs: number = performance.now()): void {
    this.flush();
    const pb = this.state.playback;
    if (pb.state === 'playing' && this.state.plan) {
      const t = Math.min(
        this.state.plan.duration,
        this.playStartT + ((nowMs - this.playStartWall) / 1000) * pb.speed,
      );
      if (t !== pb.t) this.store.set({ playback: { ...pb, t } });
    }
  }

  private flush(): void {
    const s = this.pendingStatus;
    const patch: { -readonly [K in keyof AppState]?: AppState[K] } = {};
    if (s) {
      this.pendingStatus = null;
      patch.link = s;
      if (s.measured && !same(s.measured, this.state.q)) patch.q = s.measured;
      patch.commanded = s.commanded;
      if (s.message && s.message !== this.state.link.message && s.state === 'stopped')
        patch.errors = [...this.state.errors, s.message];
    }
    if (this.traceDirty) {
      this.traceDirty = false;
      patch.trace = this.trace.slice();
    }
    this.store.set(patch);
  }

  // ---------------------------------------------------------------- arm and target

  setArm(arm: ArmModel): void {
    this.runId++;
    this.connection_?.setArm(arm);
    const s = this.state;
    this.store.set({
      arm,
      plan: null,
      planMessage: null,
      trace: [],
      targetCheck: this.check(arm, s.target, s.elbow, s.q),
      playback: { ...s.playback, t: 0, state: 'idle' },
    });
  }

  private check(arm: ArmModel, target: Pose, elbow: ElbowPreference, current: JointVector): TargetCheck {
    try {
      const r = solve(arm, target, { current, prefer: elbow });
      return r.ok ? { ok: true, q: r.q } : { ok: false, message: r.message };
    } catch (e) {
      return { ok: false, message: e instanceof Error ? e.message : String(e) };
    }
  }

  /**
   * Set the target pen pose; solves IK at once. With `preview` (default) also re-plans the move
   * from the current pose so the views and plots show it (not played).
   */
  setTarget(target: Pose, options: { preview?: boolean } = {}): TargetCheck {
    const s = this.state;
    const targetCheck = this.check(s.arm, target, s.elbow, s.q);
    this.store.set({ target, targetCheck });
    if (options.preview ?? true) this.preview();
    return targetCheck;
  }

  setElbow(elbow: ElbowPreference): void {
    this.store.set({ elbow });
    this.setTarget(this.state.target);
  }

  setSettings(patch: Partial<MoveSettings>): void {
    this.store.set((s) => ({ settings: { ...s.settings, ...patch } }));
    if (this.state.playback.state === 'idle') this.preview();
  }

  setVias(vias: readonly Pose[]): void {
    this.store.set({ vias });
  }

  /** Plan from the current pose to the target (not played), unless a move is playing. */
  preview(): PlanResult | null {
    if (this.state.playback.state !== 'idle') return null;
    return this.plan();
  }

  /** Plan from the current pose to the target and show it; returns the result. */
  plan(): PlanResult {
    const s = this.state;
    const r = planMove(s.arm, s.q, s.target, s.elbow, s.settings);
    this.applyPlan(r);
    return r;
  }

  /** Plan from the current pose through the via points (the last via point is the goal). */
  planVias(): PlanResult {
    const s = this.state;
    const r = planViaMove(s.arm, s.q, s.vias, s.elbow, s.settings);
    this.applyPlan(r);
    return r;
  }

  /** Show a move planned elsewhere (the examples panel); it plays from its own start pose. */
  setPlan(move: PlannedMove | null): void {
    this.runId++;
    this.store.set((s) => ({
      plan: move,
      planMessage: null,
      playback: { ...s.playback, t: 0, state: 'idle' },
    }));
  }

  private applyPlan(r: PlanResult): void {
    this.store.set((s) =>
      r.ok
        ? { plan: r.move, planMessage: null, playback: { ...s.playback, t: 0, state: 'idle' } }
        : { plan: null, planMessage: r.message, playback: { ...s.playback, t: 0, state: 'idle' } },
    );
  }

  // ---------------------------------------------------------------- moving

  /** Go: plan from here to the target and play it. Nothing moves when the target cannot be reached. */
  async go(): Promise<PlanResult> {
    if (this.state.playback.state !== 'idle') this.cancelRun();
    const r = this.plan();
    if (r.ok) await this.play();
    return r;
  }

  /** Drive the joints straight to q (the joint sliders); the link slews at the servos' speed. */
  async moveJoints(q: JointVector): Promise<void> {
    const c = this.requireConnection();
    if (this.state.playback.state !== 'idle') this.cancelRun();
    try {
      await c.moveTo(q);
    } catch (e) {
      this.reportError(e);
    }
    this.flush();
  }

  home(): Promise<void> {
    return this.moveJoints(this.state.arm.home);
  }

  /** Play the plan from the scrub position (from the start when at the end), or resume a pause. */
  async play(): Promise<void> {
    const c = this.requireConnection();
    const s = this.state;
    if (s.playback.state === 'playing') return;
    if (s.playback.state === 'paused') {
      this.playStartWall = performance.now();
      this.playStartT = s.playback.t;
      c.resume();
      this.store.set({ playback: { ...s.playback, state: 'playing' } });
      return;
    }
    let move = s.plan;
    if (!move) {
      const r = this.plan();
      if (!r.ok) return;
      move = r.move;
    }
    let fromT = s.playback.t >= move.duration - 1e-9 ? 0 : s.playback.t;
    // The arm moved since planning (a slider, another move): plan again from where it is.
    if (fromT === 0 && !same(move.from, s.q, 0.005) && move.space !== 'via') {
      const r =
        move.space === 'joint' && !s.targetCheck.ok
          ? planJointMove(s.arm, s.q, move.to, s.settings)
          : this.plan();
      if (!r.ok) {
        this.applyPlan(r);
        return;
      }
      move = r.move;
      this.applyPlan(r);
      fromT = 0;
    }
    const id = ++this.runId;
    const speed = this.state.playback.speed;
    const mp = toMotionPlan(move, { fromT, speed });
    this.playStartWall = performance.now();
    this.playStartT = fromT;
    this.store.set((st) => ({ playback: { ...st.playback, t: fromT, state: 'playing' } }));
    const running = c.run(mp);
    this.flush();
    const result = await running;
    if (id !== this.runId) return;
    this.flush();
    this.store.set((st) => ({
      playback: { ...st.playback, state: 'idle', t: result.completed ? move.duration : st.playback.t },
    }));
    if (!result.completed && result.reason) this.reportError(`The move did not finish: ${result.reason}`);
  }

  pause(): void {
    const s = this.state;
    if (s.playback.state !== 'playing') return;
    this.connection_?.hold();
    this.tick();
    this.store.set({ playback: { ...this.state.playback, state: 'paused' } });
  }

  /** Show the plan at time t (the ghost arm and the plot cursor); only when not playing. */
  scrub(t: number): void {
    const s = this.state;
    if (!s.plan || s.playback.state === 'playing') return;
    if (s.playback.state === 'paused') this.cancelRun();
    const tt = Math.max(0, Math.min(s.plan.duration, t));
    this.store.set({ playback: { ...this.state.playback, t: tt, state: 'idle' } });
  }

  setSpeed(speed: number): void {
    this.store.set((s) => ({ playback: { ...s.playback, speed } }));
  }

  /** The commanded joint angles of the plan at the playback time (for the scrub ghost). */
  planPose(): JointVector | null {
    const s = this.state;
    return s.plan ? sampleAt(s.plan.traj, s.playback.t) : null;
  }

  private cancelRun(): void {
    this.runId++;
    const c = this.connection_;
    if (c && (c.status().state === 'moving' || c.status().state === 'hold')) {
      // Hold where it is: a new move starts from here.
      const m = c.status().measured;
      if (c.status().state === 'hold') c.resume();
      if (m) void c.moveTo(m).catch((e: unknown) => this.reportError(e));
    }
    this.store.set((s) => ({ playback: { ...s.playback, state: 'idle' } }));
  }

  private requireConnection(): Connection {
    if (!this.connection_) throw new Error('No arm connected: choose a connection at the top of the page.');
    return this.connection_;
  }
}
