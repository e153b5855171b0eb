/**
 * Arm3R's page: the composition root. It builds the App (web/state/app.ts: one typed store plus
 * the actions, the only code that talks to the Connection), the views (3D, top view, plots) and
 * the panels, and runs one requestAnimationFrame loop that applies the link's status and redraws
 * what changed. No maths here: kinematics and planning are in src/.
 *
 * The page's connections and panels are listed here, once (CONNECTIONS and PANELS below): a new
 * panel is a module exporting `mountXPanel(app)`, which calls app.mountPanel({...}), added to PANELS;
 * a new link is a ConnectionEntry (web/state/connections.ts) added to CONNECTIONS. What a panel
 * can use of the App:
 *
 *   app.state                              // AppState: arm, q (followed, rad), commanded, target
 *                                          //   (cm, rad), targetCheck, settings (MoveRequest),
 *                                          //   vias, plan (ColumnMove: traj t/q/qd/qdd, pen path,
 *                                          //   phases, duration), playback, trace, link
 *   app.store.subscribe((s, prev) => ...)  // called after every change, with the previous state
 *   app.mountPanel({ id, title, body, order, open })  // a <details> panel in the controls column;
 *                                          //   order: pose 10, joints 20, trajectory 30, vias 35
 *   app.setArm(arm)                        // a preset or custom arm (validated by the caller)
 *   app.setTarget(pose) / app.setElbow(e) / app.setSettings(patch) / app.setVias(poses)
 *   app.plan() / app.planVias() / app.setPlan(move) / app.go() / app.play() / app.pause()
 *                                          //   (plans are made in a worker: they resolve later)
 *   app.moveJoints(q) / app.home() / app.stop() / app.reportError(e)
 *
 * The panels are mounted in the order listed (each takes its place in the column by its `order`),
 * before the simulated arm connects, so the settings panel can app.setArm() a saved arm first.
 *
 * Scripts drive the page through `window.arm3r` (web/api/, docs/api.md), in every build. Test hooks
 * (`window.__arm3r` and friends) exist only in the e2e build, whose entry module is
 * web/test-hooks/entry.ts (it imports this module, then installs them from what it exports):
 * nothing here imports them.
 */
import { sampleWorkspace } from '../src/kinematics';
import { App } from './state/app';
import { simulatedEntry, type ConnectionEntry } from './state/connections';
import { webSerialEntry } from './connection/webserial';
import { virtualArduinoEntry } from './connection/virtual-arduino';
import { posePanel } from './panels/pose';
import { jointsPanel } from './panels/joints';
import { trajectoryPanel } from './panels/trajectory';
import { viasPanel } from './panels/vias';
import { linkBar } from './panels/link';
import { writingPanel, type WritingPanelView } from './panels/writing';
import { mountSettingsPanel } from './panels/settings';
import { mountExportPanel } from './panels/export';
import { mountSerialPanels } from './panels/serial';
import { mountVirtualArduinoPanel } from './panels/virtual-arduino';
import { LazyView3D } from './views/view3d-lazy';
import { View2D, type ShadeGrid } from './views/view2d';
import { Plots } from './views/plots';
import { InkOverlay } from './views/ink';
import { StageReadout } from './views/readout';
import { columnsIndex } from '../src/app/move-columns';
import { NO_PATH } from './views/decimate';
import { setupDisplay } from './panels/display';
import { wireWritingView } from './views/writing-focus';
import { installArm3r } from './api';
import { virtualFlash } from './flash/virtual-flash';
import { serialFlash } from './flash/serial-flash';

/** The connection menu, in this order; the first is the one the page opens at load. */
const CONNECTIONS: readonly ConnectionEntry[] = [simulatedEntry, webSerialEntry, virtualArduinoEntry];

const $ = (id: string) => document.getElementById(id)!;

const controls = $('controls');
export const app = new App({ panelHost: controls, connections: CONNECTIONS });

// ---------------------------------------------------------------- errors shown in the page
const errorsEl = $('errors');
window.addEventListener('error', (e) => app.reportError(e.error ?? e.message));
window.addEventListener('unhandledrejection', (e) => app.reportError(e.reason));
function renderErrors(): void {
  const errs = app.state.errors;
  if (!errs.length) {
    errorsEl.replaceChildren();
    return;
  }
  const dismiss = document.createElement('button');
  dismiss.type = 'button';
  dismiss.textContent = 'Dismiss';
  dismiss.addEventListener('click', () => app.dismissErrors());
  const last = document.createElement('p');
  last.textContent = errs[errs.length - 1]!;
  last.append(dismiss);
  errorsEl.replaceChildren(last);
}

// ---------------------------------------------------------------- views
let pendingPick: { x: number; y: number } | null = null;
/** The 3D view: three.js is fetched once the page is ready (view3d-lazy.ts says why). */
const view3d = new LazyView3D($('view3d'));
export const view2d = new View2D($('view2d'), {
  onPick: (x, y) => {
    pendingPick = { x, y };
  },
  onNudge: (dx, dy) => {
    // A pick not yet applied (the pointer just let go) comes first.
    const t = pendingPick ? { ...app.state.target, ...pendingPick } : app.state.target;
    pendingPick = null;
    app.setTarget({ ...t, x: +(t.x + dx).toFixed(2), y: +(t.y + dy).toFixed(2) });
  },
  onCommit: () => {
    app.go().catch((e: unknown) => app.reportError(e));
  },
});
const plots = new Plots($('plots'));
/** Projector mode's large read-out of the pen, the joints and the latest message. */
const readout = new StageReadout($('stage-readout'));
/** The writing draft and the ink, over the top view. */
const inkOverlay = new InkOverlay(view2d);

let shadeKey = '';
function updateShade(): void {
  const s = app.state;
  const key = `${s.arm.name}|${s.arm.links.join()}|${s.arm.limits.flat().join()}|${s.target.phi.toFixed(3)}`;
  if (key === shadeKey) return;
  shadeKey = key;
  try {
    const g = sampleWorkspace(s.arm, s.target.phi, { resolutionCm: 0.5 });
    const grid: ShadeGrid = {
      x0: g.xs[0]!,
      y0: g.ys[0]!,
      cell: g.resolutionCm,
      nx: g.nx,
      ny: g.ny,
      inside: g.reachable,
    };
    view2d.setShade(grid);
  } catch (e) {
    view2d.setShade(null);
    app.reportError(e);
  }
}

function updateArmViews(): void {
  const s = app.state;
  // The ghost: while idle with a plan scrubbed, the plan at the scrub time; otherwise the commanded.
  const scrubbed =
    s.plan && s.playback.state === 'idle' && s.playback.t > 0 && s.playback.t < s.plan.duration;
  const ghost = scrubbed ? app.planPose() : s.commanded;
  view3d.setJoints(s.q, ghost);
  view2d.setJoints(s.q, ghost);
}

function updateTarget(): void {
  const s = app.state;
  view3d.setTarget(s.target, s.targetCheck.ok);
  view2d.setTarget(s.target, s.targetCheck.ok);
}

function updatePaths(): void {
  const s = app.state;
  const planned = s.plan?.pen ?? NO_PATH;
  view3d.setPaths(planned, s.trace);
  view2d.setPaths(planned, s.trace);
}

function updatePlots(): void {
  const p = app.state.plan;
  plots.setTrajectory(
    p ? { t: p.traj.t, q: p.traj.q, qd: p.traj.qd, qdd: p.traj.qdd, phases: p.phases } : null,
  );
}

view3d.setArm(app.state.arm);
view2d.setArm(app.state.arm);
updateShade();
updateArmViews();
updateTarget();
updatePaths();

let followedDirty = false;
app.store.subscribe((s, prev) => {
  if (s.arm !== prev.arm) {
    view3d.setArm(s.arm);
    view2d.setArm(s.arm);
  }
  if (s.arm !== prev.arm || s.target.phi !== prev.target.phi) updateShade();
  if (
    s.q !== prev.q ||
    s.commanded !== prev.commanded ||
    s.arm !== prev.arm ||
    s.playback !== prev.playback ||
    s.plan !== prev.plan
  )
    updateArmViews();
  if (s.target !== prev.target || s.targetCheck !== prev.targetCheck) updateTarget();
  if (s.plan !== prev.plan || s.trace !== prev.trace) updatePaths();
  if (s.plan !== prev.plan) updatePlots();
  if (s.playback !== prev.playback || s.plan !== prev.plan) {
    const pb = s.playback;
    plots.setCursor(s.plan && (pb.state !== 'idle' || pb.t > 0) ? pb.t : null);
    if (pb.state === 'playing' && prev.playback.state === 'idle') plots.clearFollowed();
  }
  if (s.plan && s.playback.state !== 'idle' && s.q !== prev.q) {
    plots.recordFollowed(columnsIndex(s.plan.traj, s.playback.t), s.q);
    followedDirty = true;
  }
  if (s.errors !== prev.errors) renderErrors();
  readout.update(s);
});

// ---------------------------------------------------------------- panels
/** What the Writing panel has planned (read by the e2e build's hooks only), once it is mounted. */
export let writingView: WritingPanelView | null = null;
/** Every panel of the page, mounted in this order (each finds its place in the column by `order`). */
const PANELS: readonly ((app: App) => void)[] = [
  (a) => a.mountPanel({ id: 'pose', title: 'Target pose', body: posePanel(a), order: 10 }),
  (a) => a.mountPanel({ id: 'joints', title: 'Joints', body: jointsPanel(a), order: 20 }),
  (a) => a.mountPanel({ id: 'trajectory', title: 'Trajectory', body: trajectoryPanel(a), order: 30 }),
  (a) => a.mountPanel({ id: 'vias', title: 'Via points', body: viasPanel(a), order: 35, open: false }),
  // Folded at start, so their code is fetched when they are first opened (PanelSpec.body).
  (a) =>
    a.mountPanel({
      id: 'examples',
      title: 'Paper examples',
      order: 40,
      open: false,
      body: {
        load: () => import('./panels/examples').then((m) => m.examplesPanel(a)),
      },
    }),
  (a) =>
    a.mountPanel({
      id: 'explain',
      title: 'How it was computed',
      order: 45,
      open: false,
      body: {
        load: (d) => import('./panels/explain').then((m) => m.explainBody(a, d)),
      },
    }),
  mountSettingsPanel,
  mountExportPanel,
  mountSerialPanels,
  mountVirtualArduinoPanel,
  (a) =>
    a.mountPanel({
      id: 'program',
      title: 'Program',
      order: 41,
      open: false,
      body: {
        load: () =>
          Promise.all([import('./panels/program'), a.programs()]).then(([m, runner]) =>
            m.programPanel(a, runner),
          ),
      },
    }),
  (a) => {
    writingView = writingPanel(a, inkOverlay);
  },
];

linkBar(app, $('link'));
$('loading').remove();
for (const mount of PANELS) {
  try {
    mount(app);
  } catch (e) {
    app.reportError(e);
  }
}
setupDisplay();
readout.update(app.state);
wireWritingView(app, view2d, inkOverlay);

// ---------------------------------------------------------------- frame loop
const FRAME_LOG = 2000;

/** One animation frame's work, as the frame loop records it. */
export interface FrameRecord {
  /** Script time of the frame's work (ms). */
  readonly ms: number;
  readonly drag: boolean;
  readonly playing: boolean;
  /** When the frame started (ms, performance.now()). */
  readonly at: number;
}

/** Script time (ms) of each recent frame's work, and what the frame did. */
export const frameLog: FrameRecord[] = [];
let frameCount = 0;
function frame(): void {
  const t0 = performance.now();
  const drag = pendingPick !== null;
  try {
    if (pendingPick) {
      const p = pendingPick;
      pendingPick = null;
      app.setTarget({ ...app.state.target, x: p.x, y: p.y });
    }
    app.tick();
    if (followedDirty && frameCount % 3 === 0) {
      followedDirty = false;
      plots.flushFollowed();
    }
    view2d.render();
    inkOverlay.render();
    view3d.render();
  } catch (e) {
    app.reportError(e);
  }
  const dt = performance.now() - t0;
  frameLog.push({ ms: dt, drag, playing: app.state.playback.state === 'playing', at: t0 });
  if (frameLog.length > FRAME_LOG) frameLog.shift();
  frameCount++;
  requestAnimationFrame(frame);
}

// ---------------------------------------------------------------- what a reload would cut short
/** A flash, a program or a move running now, in the words of the update bar (web/pwa/), or null. */
function busyWith(): string | null {
  if (virtualFlash.busy || serialFlash.busy) return 'the flash';
  if (app.loadedPrograms?.state.running) return 'the program';
  const job = app.state.job;
  if (
    (job && (job.phase === 'running' || job.phase === 'held' || job.phase === 'aborting')) ||
    app.state.playback.state === 'playing'
  )
    return 'the move';
  return null;
}
function watchActivity(fn: () => void): void {
  // The program sequencer is loaded with the first program (App.programs()); every program step is
  // a job, so it is heard from the first job after it is loaded.
  let programs = false;
  app.store.subscribe((s, prev) => {
    if (s.job === prev.job && s.playback.state === prev.playback.state) return;
    if (!programs && app.loadedPrograms) {
      programs = true;
      app.loadedPrograms.store.subscribe(fn);
    }
    fn();
  });
  virtualFlash.subscribe(fn);
  serialFlash.subscribe(fn);
}

// ---------------------------------------------------------------- start
let ready = false;
/** Whether the page has finished starting (the first link connected, the first plan drawn). */
export const isReady = (): boolean => ready;

const started = app
  .connect(CONNECTIONS[0]!.id)
  // Ready once the first preview (planned in the worker) is shown.
  .then(() => app.preview())
  .then(() => {
    ready = true;
    document.body.dataset.ready = 'true';
    performance.mark('arm3r:ready');
    void view3d.load();
    // Offline after this visit, and new versions offered, never swapped in (web/pwa/).
    void import('./pwa')
      .then((m) => m.startPwa({ host: $('pwa'), busyWith, watch: watchActivity }))
      .catch(() => undefined);
  })
  .catch((e: unknown) => app.reportError(e));
// The scripting API (docs/api.md), in every build; its calls wait for the page's start.
installArm3r(app, started);
requestAnimationFrame(frame);
