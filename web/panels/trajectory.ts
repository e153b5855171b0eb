/**
 * Trajectory panel: from the current pose to the target. Profile (the profile table's entries), space
 * (joint, Cartesian straight line), a duration or "as fast as the servos allow", the LSPB cruise
 * speed with its valid range, the quintic's boundary velocities and accelerations; Plan, Play /
 * Pause, a scrub slider and the playback speed.
 *
 * Speed: next to the duration the plan's servo check is shown (src/app/plan.ts runs it on every
 * plan): how near the plan comes to a limit, or why the servos cannot follow it, with the field
 * marked invalid and a "Stretch to fit" button that applies the shortest duration that fits.
 *
 * Beginners first: the boundary conditions (twelve boxes, all 0 = rest to rest) are folded under
 * "Start and end velocities" and open by themselves when a value is not 0 (a share link, a
 * file). A line under Play says what it does: Plan only draws the move; Play drives the arm
 * through the connection in use, and says which.
 */
import type { JointVector } from '../../src/arm';
import { numberIn, parseField } from '../../src/app/fields';
import type { MoveRequest, Space } from '../../src/app/plan';
import type { ColumnMove } from '../../src/app/move-columns';
// From the modules, not the library's index: importing the index would put the whole trajectory
// library (which runs in the planning workers) in the page's first load.
import { MAX_DURATION_S } from '../../src/trajectory/bounds';
import { PROFILES, PROFILE_TABLE, type BoundaryName } from '../../src/trajectory/profiles';
import type { Profile } from '../../src/trajectory/types';
import type { ViolationKind } from '../../src/trajectory/feasibility';
import type { App } from '../state/app';
import { D2R, field, fixed, h, numberInput, R2D, segmented, setDisabled, setText } from './dom';

export function trajectoryPanel(app: App): HTMLElement {
  const root = h('div', { role: 'group', 'aria-label': 'Trajectory' });
  const s0 = app.state.settings;

  const profile = segmented<Profile>(
    'Profile',
    'traj-profile',
    PROFILES.map((value) => ({ value, label: PROFILE_TABLE[value].label })),
    s0.profile,
    (v) => apply({ profile: v }),
  );
  const space = segmented<Space>(
    'Space',
    'traj-space',
    [
      { value: 'joint', label: 'Joint' },
      { value: 'cartesian', label: 'Cartesian line' },
    ],
    s0.space,
    (v) => {
      // V is in deg/s in joint space and in cm/s along a line: a value typed for one is not the other.
      if (v !== app.state.settings.space && app.state.settings.lspbV !== null) {
        vInput.value = '';
        vInput.setAttribute('aria-invalid', 'false');
        localErrors.delete('V');
        apply({ space: v, lspbV: null });
      } else apply({ space: v });
    },
  );

  // Timing
  const durInput = numberInput({
    id: 'traj-duration',
    step: '0.1',
    min: String(s0.periodS),
    max: String(MAX_DURATION_S),
    'aria-label': 'Duration (s)',
    'aria-describedby': 'traj-duration-msg',
  });
  durInput.value = s0.duration === 'auto' ? '2' : String(s0.duration);
  const timing = segmented<'fixed' | 'auto'>(
    'Timing',
    'traj-timing',
    [
      { value: 'fixed', label: 'Duration' },
      { value: 'auto', label: 'As fast as the servos allow' },
    ],
    s0.duration === 'auto' ? 'auto' : 'fixed',
    () => readTiming(),
  );
  // The plan's servo check, where the duration is typed.
  const stretchBtn = h(
    'button',
    { type: 'button', id: 'traj-stretch', hidden: true, 'aria-describedby': 'traj-duration-msg' },
    'Stretch to fit',
  );
  const durMsg = h('p', { class: 'msg msg-note', id: 'traj-duration-msg', 'aria-live': 'polite' });
  const durRow = h('div', { class: 'row' }, field('Duration (s)', durInput), stretchBtn);

  // LSPB cruise speed
  const vInput = numberInput({
    id: 'traj-v',
    step: '1',
    placeholder: 'default',
    'aria-describedby': 'traj-v-range',
  });
  const vLabel = h('label', { for: vInput.id }, 'Cruise speed V');
  const vRange = h('span', { class: 'msg msg-note', id: 'traj-v-range' });
  const vNote = h('span', { class: 'msg msg-note', id: 'traj-v-note' });
  const vRow = h('div', { class: 'field', id: 'traj-v-row' }, vLabel, vInput, vRange, vNote);

  // Boundary conditions (joint space: cubic velocities; quintic velocities and accelerations).
  const bNames = ['qd0', 'qdf', 'qdd0', 'qddf'] as const;
  const bLabels = { qd0: 'v start', qdf: 'v end', qdd0: 'a start', qddf: 'a end' };
  const bInputs: Record<(typeof bNames)[number], HTMLInputElement[]> = {
    qd0: [],
    qdf: [],
    qdd0: [],
    qddf: [],
  };
  const bRows: Record<string, HTMLTableRowElement> = {};
  const bTable = h(
    'table',
    { class: 'boundary' },
    h('caption', { class: 'field-label' }, 'Boundary conditions (deg/s, deg/s²)'),
    h('tr', {}, h('td', {}), ...[1, 2, 3].map((j) => h('th', { scope: 'col' }, `θ${j}`))),
  );
  for (const n of bNames) {
    const cells = [0, 1, 2].map((j) => {
      const i = numberInput({ id: `traj-${n}-${j + 1}`, step: '1', 'aria-label': `${bLabels[n]} θ${j + 1}` });
      i.value = '0';
      i.addEventListener('change', () => readBoundary());
      bInputs[n].push(i);
      return h('td', {}, i);
    });
    const tr = h('tr', {}, h('th', { scope: 'row' }, bLabels[n]), ...cells);
    bRows[n] = tr;
    bTable.append(tr);
  }
  const bNote = h('p', { class: 'msg msg-note', id: 'traj-boundary-note' });
  const bFold = h(
    'details',
    { class: 'advanced', id: 'traj-advanced' },
    h('summary', {}, 'Start and end velocities, accelerations (0: from rest to rest)'),
    bTable,
  );
  const bBox = h('div', { id: 'traj-boundary' }, bFold, bNote);

  // Actions and playback
  const planBtn = h('button', { type: 'button', id: 'traj-plan' }, 'Plan');
  const playBtn = h('button', { type: 'button', class: 'primary', id: 'traj-play' }, 'Play');
  const scrub = h('input', {
    type: 'range',
    id: 'traj-scrub',
    class: 'scrub',
    min: '0',
    max: '1',
    step: '0.01',
    value: '0',
  });
  const timeOut = h('output', { id: 'traj-time', for: scrub.id }, '0.00 s');
  const speed = h(
    'select',
    { id: 'traj-speed' },
    ...[0.25, 0.5, 1, 2].map((v) => h('option', { value: String(v), selected: v === 1 }, `${v}×`)),
  );
  const info = h('p', { class: 'readout', id: 'traj-info' });
  const playNote = h('p', { class: 'msg msg-note', id: 'traj-play-note' });
  const msg = h('p', { class: 'msg msg-bad', id: 'traj-msg', role: 'status', 'aria-live': 'polite' });

  root.append(
    profile.element,
    space.element,
    timing.element,
    durRow,
    durMsg,
    vRow,
    bBox,
    h('div', { class: 'row' }, planBtn, playBtn, field('Speed', speed)),
    playNote,
    h('div', { class: 'field' }, h('label', { for: scrub.id }, 'Time'), scrub, timeOut),
    info,
    msg,
  );

  const localErrors = new Map<string, string>();
  /** The panel's field errors first, then why planning failed (a duration problem is shown at the field). */
  const showLocal = () => {
    const pm = app.state.planFailure?.field === 'duration' ? null : app.state.planMessage;
    const local = [...localErrors].filter(([k]) => k !== 'duration').map(([, m]) => m);
    msg.textContent = [...local, ...(pm ? [`Cannot plan: ${pm}.`] : [])].join(' ');
    renderDuration();
  };

  /** The duration's message: a typing error, why the servos cannot follow the plan, or its check. */
  function renderDuration() {
    const s = app.state;
    const auto = s.settings.duration === 'auto';
    const local = auto ? undefined : localErrors.get('duration');
    const f = !auto && s.planFailure?.field === 'duration' ? s.planFailure : null;
    const bad = local !== undefined || f !== null;
    durInput.setAttribute('aria-invalid', String(bad));
    const text = local ?? (f ? `${f.message}.` : s.plan ? checkNote(s.plan, auto) : '');
    setText(durMsg, text);
    durMsg.className = `msg ${bad ? 'msg-bad' : 'msg-note'}`;
    stretchBtn.hidden = local !== undefined || f?.shortest === undefined;
  }

  // The same action as the pose panel's, next to Go (App.stretchToFit); the field follows the settings.
  stretchBtn.addEventListener('click', () => app.stretchToFit());

  function apply(patch: Partial<MoveRequest>) {
    app.setSettings(patch);
  }

  function readTiming() {
    const auto = timing.inputs.find((i) => i.checked)?.value === 'auto';
    durInput.disabled = auto;
    if (auto) {
      localErrors.delete('duration');
      apply({ duration: 'auto' });
      return;
    }
    // One sample period to MAX_DURATION_S: the range the planner accepts.
    const r = parseField(durInput.value, {
      label: 'duration',
      unit: 's',
      what: 'a time',
      min: app.state.settings.periodS,
      max: MAX_DURATION_S,
    });
    if (!r.ok) localErrors.set('duration', r.message + '.');
    else {
      localErrors.delete('duration');
      apply({ duration: r.value });
    }
    showLocal();
  }
  durInput.addEventListener('input', readTiming);

  function readV() {
    const cart = app.state.settings.space === 'cartesian';
    if (vInput.value.trim() === '') {
      localErrors.delete('V');
      vInput.setAttribute('aria-invalid', 'false');
      apply({ lspbV: null });
      showLocal();
      return;
    }
    const r = parseField(vInput.value, {
      label: 'V',
      unit: cart ? 'cm/s' : 'deg/s',
      what: 'a speed',
      min: 0,
      minExclusive: true,
    });
    vInput.setAttribute('aria-invalid', String(!r.ok));
    if (!r.ok) localErrors.set('V', r.message + '.');
    else {
      localErrors.delete('V');
      apply({ lspbV: cart ? r.value : r.value * D2R });
    }
    showLocal();
  }
  vInput.addEventListener('input', readV);

  function readBoundary() {
    const out: Partial<Record<(typeof bNames)[number], JointVector>> = {};
    let bad = false;
    for (const n of bNames) {
      const unit = n.startsWith('qdd') ? 'deg/s²' : 'deg/s';
      const vals = bInputs[n].map((i, j) => {
        const r = parseField(i.value, { label: `${bLabels[n]} θ${j + 1}`, unit, what: 'a number' });
        i.setAttribute('aria-invalid', String(!r.ok));
        if (!r.ok) {
          bad = true;
          localErrors.set('boundary', r.message + '.');
          return 0;
        }
        return r.value * D2R;
      });
      out[n] = vals as unknown as JointVector;
    }
    if (!bad) {
      localErrors.delete('boundary');
      apply(out);
    }
    showLocal();
  }

  planBtn.addEventListener('click', () => {
    void app.plan().then(showLocal);
  });
  playBtn.addEventListener('click', () => {
    const st = app.state.playback.state;
    if (st === 'playing') app.pause();
    else app.play().catch((e: unknown) => app.reportError(e));
  });
  scrub.addEventListener('input', () => app.scrub(Number(scrub.value)));
  speed.addEventListener('change', () => app.setSpeed(Number(speed.value)));

  function renderSettings() {
    const s = app.state.settings;
    profile.set(s.profile);
    space.set(s.space);
    // The fields the profile's table entry asks for: fixed duration (fields), 'auto' (timedAccepts).
    const entry = PROFILE_TABLE[s.profile];
    const fields: readonly BoundaryName[] = entry.fields;
    const timed: readonly BoundaryName[] = entry.timedAccepts;
    vRow.hidden = !fields.includes('V');
    const cart = s.space === 'cartesian';
    const auto = s.duration === 'auto';
    // Settings applied from elsewhere (a share link, a file, Stretch to fit) show in the fields.
    timing.set(auto ? 'auto' : 'fixed');
    durInput.disabled = auto;
    if (!auto && numberIn(durInput.value) !== s.duration) {
      // A duration applied from elsewhere replaces what was typed, and the typing error with it.
      durInput.value = String(s.duration);
      localErrors.delete('duration');
    }
    vLabel.textContent = `Cruise speed V (${cart ? 'cm/s along the line' : 'deg/s, farthest joint'})`;
    vInput.disabled = auto;
    vNote.textContent = auto
      ? 'As fast as the servos allow: the time scaling picks V.'
      : cart
        ? 'Empty: the default 1.5 L / T (L: the line’s length).'
        : 'Empty: the default 1.5 D / T.';
    const joint = !cart;
    bBox.hidden = !bNames.some((n) => fields.includes(n) || timed.includes(n));
    // Conditions that are not rest to rest are never hidden.
    if (bNames.some((n) => s[n].some((v) => v !== 0))) bFold.open = true;
    for (const n of bNames) {
      const on = joint && (auto ? timed : fields).includes(n);
      for (const i of bInputs[n]) i.disabled = !on;
      bRows[n]!.classList.toggle('is-off', !on);
    }
    bNote.textContent = !joint
      ? 'A Cartesian line starts and ends at rest. From full stretch (home) its start needs time; as fast as the servos allow slows only there.'
      : auto
        ? timed.length
          ? `As fast as the servos allow takes the start and end velocities (${entry.label}).`
          : 'As fast as the servos allow plans rest to rest.'
        : !fields.some((n) => n.startsWith('qd'))
          ? `A ${entry.label.toLowerCase()} move with a set duration is rest to rest; as fast as the servos allow takes velocities.`
          : !fields.includes('qdd0')
            ? `A ${entry.label.toLowerCase()} sets velocities only; its accelerations follow.`
            : '';
  }

  function renderPlan() {
    const s = app.state;
    const p = s.plan;
    if (p) {
      const where = p.space === 'via' ? 'via points' : p.space === 'joint' ? 'joint space' : 'Cartesian line';
      info.textContent = `${PROFILE_TABLE[p.profile].label} · ${where} · ${fixed(p.duration, 2)} s · ${p.traj.t.length} samples`;
      scrub.max = String(p.duration);
      scrub.disabled = false;
      playBtn.disabled = false;
    } else {
      info.textContent = 'No move planned.';
      scrub.max = '1';
      scrub.disabled = true;
    }
    // The unit V is typed in now: deg/s of the farthest joint, or cm/s along a Cartesian line.
    const vUnit = s.settings.space === 'cartesian' ? 'cm/s' : 'deg/s';
    if (p?.speedRange) {
      const r = p.speedRange;
      const k = r.unit === 'rad/s' ? R2D : 1;
      const unit = r.unit === 'rad/s' ? 'deg/s' : 'cm/s';
      vRange.textContent = `allowed ${fixed(r.min * k, 1)} to ${fixed(r.max * k, 1)} ${unit} for this move (used: ${fixed(r.used * k, 1)})`;
      vRange.dataset.unit = unit;
      vInput.placeholder = fixed(r.used * k, 1);
    } else if (!p && (vRange.textContent === '' || vRange.dataset.unit !== vUnit)) {
      // A refused plan keeps the last range while V is typed in the same unit; a range in the
      // other unit (a joint move's deg/s under a line's cm/s label) is never left standing.
      vRange.textContent = `plan a move to see the allowed range (${vUnit})`;
      vRange.dataset.unit = vUnit;
      vInput.placeholder = 'default';
    }
    showLocal();
  }

  /** What Play does, with the link it drives. */
  function renderPlayNote() {
    const c = app.connection;
    setText(
      playNote,
      c && app.state.link.state !== 'disconnected'
        ? `Plan only draws the move. Play drives the arm along it: ${c.label}${c.kind === 'simulated' ? ' (no hardware)' : ''}.`
        : 'Plan only draws the move. Play needs a connection (top of the page) to drive the arm.',
    );
  }

  function renderPlayback() {
    const pb = app.state.playback;
    const label = pb.state === 'playing' ? 'Pause' : pb.state === 'paused' ? 'Resume' : 'Play';
    if (playBtn.textContent !== label) {
      playBtn.textContent = label;
      playBtn.setAttribute('aria-label', label);
    }
    scrub.value = String(pb.t);
    const dur = app.state.plan?.duration ?? 0;
    setText(timeOut, `${fixed(pb.t, 2)} / ${fixed(dur, 2)} s`);
    setDisabled(speed, pb.state !== 'idle');
  }

  renderSettings();
  renderPlan();
  renderPlayback();
  renderPlayNote();
  app.store.subscribe((s, prev) => {
    if (s.connectionId !== prev.connectionId || s.link.state !== prev.link.state) renderPlayNote();
    if (s.settings !== prev.settings) renderSettings();
    if (s.plan !== prev.plan || s.planMessage !== prev.planMessage || s.planFailure !== prev.planFailure)
      renderPlan();
    if (s.playback !== prev.playback || s.plan !== prev.plan) renderPlayback();
  });
  return root;
}

/** What each kind of limit is called next to the duration. */
const LIMIT_WORDS: Record<ViolationKind, string> = {
  speed: 'speed',
  step: 'speed',
  accel: 'acceleration',
  jump: 'acceleration',
  range: 'range',
  nonfinite: 'range',
  time: 'range',
};

/**
 * The check of a plan that fits: the share of the nearest limit it uses. The check's usage is a
 * time-scaling factor k: a speed uses k of its limit, an acceleration k^2.
 */
function checkNote(p: ColumnMove, auto: boolean): string {
  const by = p.check.limitedBy;
  if (!by) return 'Nothing moves.';
  const k = p.check.usage;
  const word = LIMIT_WORDS[by.kind];
  const share = Math.round(100 * (word === 'acceleration' ? k * k : k));
  if (!auto) return `The servos can follow it: ${by.name} uses ${share}% of its ${word}.`;
  const how = p.alongPath ? ', timed along the path (slow only near full stretch)' : '';
  return `As fast as the servos allow: ${fixed(p.duration, 2)} s${how}, set by ${by.name}'s ${word}.`;
}
