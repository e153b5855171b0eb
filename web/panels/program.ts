/**
 * Program panel: teach and replay. A program is a list of steps (move to a pose, joint move,
 * straight line, via path, pen, wait, write text, home; src/program). Teach adds where the arm is
 * now (after a drag, a slider move, or jogging a relaxed board by hand) as a step; each step can be
 * edited, moved up or down, duplicated or deleted. Check plans the whole program from where the
 * arm is and marks the first step it cannot do, with why; Run, Step and Loop check first, so
 * nothing moves until the whole program passes (src/app/program-runner.ts, the App's one sequencer,
 * runs it on the App's job runner, one job per step). The running step is highlighted and the progress shown. The program is
 * the App's (saved with the settings, in the share link); it is exported and imported as a
 * versioned JSON file here.
 */
import { deleteStep, duplicateStep, insertStep, moveStep, replaceStep } from '../../src/program/edit';
import { EXAMPLE_PROGRAMS } from '../../src/program/examples';
import { stepLabel } from '../../src/program/label';
import { TEACH_KINDS, pagePoseOf, teachStep, type TeachKind } from '../../src/program/teach';
import { STEP_KINDS, type Program, type Step, type StepKind } from '../../src/program/types';
import { MAX_PROGRAM_CHARS, parseProgram, programToJson } from '../../src/program/validate';
import type { App } from '../state/app';
import type { ProgramRunner, ProgramRunResult } from '../../src/app/program-runner';
import type { ColumnMove } from '../../src/app/move-columns';
import { field, fixed, h, setDisabled, setText } from './dom';
import { jsonImport } from './json-import';
import { stepForm, type StepForm } from './program-step-form';
import { download } from './settings';
import { relaxControl } from './program-relax';

const KIND_NAMES: Record<StepKind, string> = {
  move: 'Move to a pose',
  joints: 'Joint move',
  line: 'Straight line',
  via: 'Via path',
  pen: 'Pen up or down',
  wait: 'Wait',
  write: 'Write text',
  home: 'Home',
};
const TEACH_NAMES: Record<TeachKind, string> = { move: 'a move', line: 'a line', joints: 'a joint move' };

/** A new step of this kind, where the page is now (the target pose, the joints). */
function newStep(app: App, kind: StepKind): Step {
  const s = app.state;
  const t = pagePoseOf(s.arm, s.q);
  const target = {
    x: +s.target.x.toFixed(2),
    y: +s.target.y.toFixed(2),
    phi: +((s.target.phi * 180) / Math.PI).toFixed(2),
  };
  switch (kind) {
    case 'move':
    case 'line':
      return { kind, pose: target };
    case 'joints':
      return teachStep(s.arm, s.q, 'joints');
    case 'via':
      return { kind, points: [t, target] };
    case 'pen':
      return { kind, pen: 'down' };
    case 'wait':
      return { kind, seconds: 1 };
    case 'write':
      return { kind, text: 'HI' };
    case 'home':
      return { kind };
  }
}

/** The options of a step in a few words ("quintic, 2 s, elbow up"). */
function stepOptions(s: Step): string {
  const parts: string[] = [];
  if ('elbow' in s && s.elbow) parts.push(`elbow ${s.elbow}`);
  if (s.kind === 'via') parts.push(s.space === 'cartesian' ? 'straight lines' : 'joint space');
  if (s.kind === 'write')
    parts.push(`${s.height ?? 2} cm letters`, ...(s.font === 'hershey' ? ['Hershey'] : []));
  if ('profile' in s || 'duration' in s) {
    const t = s as { profile?: string; duration?: number | 'auto' };
    parts.push(t.profile ?? 'quintic');
    parts.push(typeof t.duration === 'number' ? `${t.duration} s` : 'as fast as the servos allow');
  } else if (s.kind === 'move' || s.kind === 'line' || s.kind === 'joints' || s.kind === 'home') {
    parts.push('quintic, as fast as the servos allow');
  }
  return parts.join(', ');
}

/**
 * The result of a run in the panel's words: refused by the check (nothing moved), or ended on the
 * way (E-STOP, the link, another move) with the step it was on.
 */
function resultText(r: ProgramRunResult, what: string, refused: boolean): { text: string; ok: boolean } {
  if (r.ok) return { text: `${what}: done.`, ok: true };
  if (r.message === 'the program was stopped') return { text: 'Stopped.', ok: true };
  const msg = r.message.replace(/\.$/, '');
  // A loop's later pass refused by its check ends the loop; the passes before it did move.
  const how = !refused ? 'not finished' : /^pass \d+ /.test(r.message) ? 'ended' : 'refused, nothing moved';
  return { text: `${what} ${how}: ${msg}.`, ok: false };
}

export function programPanel(app: App, runner: ProgramRunner<ColumnMove>): HTMLElement {
  const root = h('div', { class: 'program' });
  const name = h('input', {
    type: 'text',
    id: 'program-name',
    maxlength: 80,
    autocomplete: 'off',
    placeholder: 'Untitled program',
  });
  const list = h('ol', { class: 'program-steps', id: 'program-steps', 'aria-label': 'Program steps' });
  const empty = h(
    'p',
    { class: 'msg msg-note', id: 'program-empty' },
    'No steps yet. Move the arm (the joint sliders, or Go to a target), then Teach.',
  );

  const teachAs = h('select', { id: 'program-teach-as', 'aria-label': 'Teach as' });
  for (const k of TEACH_KINDS) teachAs.append(h('option', { value: k }, TEACH_NAMES[k]));
  const teach = h('button', { type: 'button', class: 'primary', id: 'program-teach' }, 'Teach');
  const addKind = h('select', { id: 'program-add-kind', 'aria-label': 'Kind of step to add' });
  for (const k of STEP_KINDS) addKind.append(h('option', { value: k }, KIND_NAMES[k]));
  const add = h('button', { type: 'button', id: 'program-add' }, 'Add');

  const check = h('button', { type: 'button', id: 'program-check' }, 'Check');
  const run = h('button', { type: 'button', class: 'primary', id: 'program-run' }, 'Run');
  const step = h('button', { type: 'button', id: 'program-step' }, 'Step');
  const loop = h('button', { type: 'button', id: 'program-loop' }, 'Loop');
  const stop = h('button', { type: 'button', id: 'program-stop' }, 'Stop');
  const bar = h('progress', { id: 'program-progress', max: 1, value: 0, 'aria-label': 'Program progress' });
  const progress = h('p', { class: 'msg msg-note', id: 'program-status', role: 'status' });
  const msg = h('p', { class: 'msg', id: 'program-msg', role: 'status', 'aria-live': 'polite' });

  const example = h('button', { type: 'button', id: 'program-example' }, 'Open the paper’s writing demo');
  const exportBtn = h('button', { type: 'button', id: 'program-export' }, 'Export JSON');
  const importer = jsonImport('program-import', 'Program file to import', MAX_PROGRAM_CHARS);
  const clear = h('button', { type: 'button', id: 'program-clear' }, 'Clear');
  const relax = relaxControl(app);

  root.append(
    field('Name', name),
    list,
    empty,
    h('div', { class: 'row program-teach' }, teach, h('label', { for: 'program-teach-as' }, 'as'), teachAs),
    h(
      'p',
      { class: 'msg msg-note', id: 'program-teach-note' },
      'Teach records where the arm is; Add starts a move at the target (a drag in the top view, the Pose fields).',
    ),
    relax.element,
    h('div', { class: 'row' }, addKind, add),
    h('div', { class: 'row program-run' }, check, run, step, loop, stop),
    bar,
    progress,
    msg,
    h('div', { class: 'row' }, example),
    h('div', { class: 'row' }, exportBtn, importer.button, importer.input, clear),
    h(
      'p',
      { class: 'msg msg-note' },
      'Run, Step and Loop check the whole program first: nothing moves unless every step can be done.',
    ),
  );

  const say = (text: string, ok: boolean) => {
    msg.className = `msg ${ok ? 'msg-ok' : 'msg-bad'}`;
    msg.textContent = text;
  };
  const program = () => app.state.program;
  const setProgram = (p: Program) => {
    runner.reset();
    app.setProgram(p);
  };
  const added = (r: { ok: true; program: Program } | { ok: false; message: string }, what: string) => {
    if (!r.ok) return say(`${what} was not added: ${r.message}.`, false);
    setProgram(r.program);
    say('', true);
  };

  // ------------------------------------------------------------ editing
  let editing: { index: number; form: StepForm } | null = null;

  teach.addEventListener('click', () => {
    const kind = teachAs.value as TeachKind;
    const s = app.state;
    const taught = teachStep(s.arm, s.q, kind);
    added(insertStep(program(), taught), 'The taught pose');
    if (program().steps.at(-1) === taught)
      say(`Taught step ${program().steps.length}: ${stepLabel(taught)}.`, true);
  });
  add.addEventListener('click', () => {
    const kind = addKind.value as StepKind;
    const r = insertStep(program(), newStep(app, kind));
    added(r, 'The step');
    if (r.ok) openEditor(r.program.steps.length - 1);
  });
  name.addEventListener('change', () => app.setProgram({ ...program(), name: name.value.slice(0, 80) }));

  function openEditor(index: number): void {
    const s = program().steps[index];
    if (!s) return;
    const form = stepForm(s, 'program-edit');
    editing = { index, form };
    form.element.addEventListener('submit', (e) => {
      e.preventDefault();
      const r = form.read();
      if (!r.ok) return say(`Step ${index + 1} was not changed: ${r.message}.`, false);
      editing = null;
      setProgram(replaceStep(program(), index, r.step));
      say(`Step ${index + 1} saved.`, true);
    });
    form.element.querySelector('.step-cancel')!.addEventListener('click', () => {
      editing = null;
      renderList();
    });
    renderList();
    form.element.querySelector<HTMLElement>('input, select, textarea')?.focus();
  }

  function tool(
    label: string,
    text: string,
    cls: string,
    disabled: boolean,
    act: () => void,
  ): HTMLButtonElement {
    const b = h('button', { type: 'button', class: cls, 'aria-label': label, title: label, disabled }, text);
    b.addEventListener('click', act);
    return b;
  }

  function stepItem(s: Step, i: number, n: number): HTMLLIElement {
    const edit = h(
      'button',
      { type: 'button', class: 'step-label', 'aria-expanded': String(editing?.index === i) },
      stepLabel(s),
    );
    edit.addEventListener('click', () =>
      editing?.index === i ? ((editing = null), renderList()) : openEditor(i),
    );
    const refocus = (j: number, cls: string) =>
      requestAnimationFrame(() => list.children[j]?.querySelector<HTMLButtonElement>(cls)?.focus());
    const li = h(
      'li',
      { class: 'program-step', 'data-index': i },
      h('span', { class: 'num' }, String(i + 1)),
      h('div', { class: 'step-main' }, edit, h('span', { class: 'step-opts' }, stepOptions(s))),
      h(
        'div',
        { class: 'step-tools' },
        tool(`Move step ${i + 1} up`, '↑', 'up', i === 0, () => {
          setProgram(moveStep(program(), i, -1));
          refocus(i - 1, '.up');
        }),
        tool(`Move step ${i + 1} down`, '↓', 'down', i === n - 1, () => {
          setProgram(moveStep(program(), i, 1));
          refocus(i + 1, '.down');
        }),
        tool(`Duplicate step ${i + 1}`, 'Copy', 'dup', false, () =>
          added(duplicateStep(program(), i), 'The copy'),
        ),
        tool(`Delete step ${i + 1}`, '✕', 'del', false, () => setProgram(deleteStep(program(), i))),
      ),
    );
    if (editing?.index === i) li.append(editing.form.element);
    return li;
  }

  function renderList(): void {
    const p = program();
    if (editing && p.steps[editing.index] === undefined) editing = null;
    list.replaceChildren(...p.steps.map((s, i) => stepItem(s, i, p.steps.length)));
    empty.hidden = p.steps.length > 0;
    if (document.activeElement !== name) name.value = p.name;
    mark();
  }

  // ------------------------------------------------------------ running
  /** The running (or last run) step highlighted; the step a check refused marked, with why. */
  function mark(): void {
    const r = runner.state;
    // The page has one sequencer (a script's moves run on it too): only this program's steps show.
    const mine = r.program === program();
    const refused = mine && r.refused && r.refused.step > 0 ? r.refused.step - 1 : -1;
    const current = mine && r.running ? r.current : null;
    [...list.children].forEach((li, i) => {
      li.classList.toggle('running', current === i);
      li.classList.toggle('failed', i === refused);
      if (current === i) li.setAttribute('aria-current', 'step');
      else li.removeAttribute('aria-current');
      let why = li.querySelector<HTMLElement>('.step-why');
      if (i === refused) {
        if (!why) li.append((why = h('p', { class: 'msg msg-bad step-why' })));
        setText(why, r.refused!.message.replace(/^step \d+ \([^)]*\)+: /, ''));
      } else why?.remove();
    });
  }

  function showProgress(): void {
    const r = runner.state;
    const job = app.state.job;
    const n = program().steps.length;
    // A script's run on the page's one sequencer leaves the panel's buttons as they are: Run
    // replaces it, as a move started in the page replaces a script's.
    const busy = r.running && r.program === program();
    setDisabled(run, busy || n === 0);
    setDisabled(step, busy || n === 0);
    setDisabled(loop, busy || n === 0);
    setDisabled(check, busy || r.checking !== null || n === 0);
    setDisabled(stop, !busy);
    const total = r.totalS;
    bar.value = total > 0 ? Math.min(1, r.doneS / total) : 0;
    if (r.current === null || r.mode === null || r.program !== program())
      return setText(progress, n ? `${n} step${n === 1 ? '' : 's'}.` : '');
    const s = program().steps[r.current];
    const where = `Step ${r.current + 1} of ${n}${s ? `: ${stepLabel(s)}` : ''}`;
    const pass = r.mode === 'loop' ? ` · pass ${r.passes + 1}` : '';
    const time = total > 0 ? ` · ${fixed(r.doneS, 1)} of ${fixed(total, 1)} s` : '';
    const state = r.running ? (job && job.phase === 'held' ? ' (held)' : '') : ` · ${r.message ?? 'done'}`;
    setText(progress, `${where}${pass}${time}${state}`);
  }

  /** What is running now ("Loop"), while the runner checks and runs it. */
  let starting: string | null = null;
  /** What asked for the check being made ("Check", "Run"), for its progress. */
  let checking: string | null = null;
  const start = async (what: string, go: () => Promise<ProgramRunResult>) => {
    editing = null;
    starting = what;
    checking = what;
    say(`${what}: checking the program…`, true);
    const r = await go();
    starting = null;
    checking = null;
    const t = resultText(r, what, !r.ok && runner.state.refused !== null);
    say(t.text, t.ok);
  };
  check.addEventListener('click', async () => {
    checking = 'Check';
    say('Check: checking the program…', true);
    setDisabled(check, true);
    const r = await runner.check(program());
    checking = null;
    showProgress();
    if (r.ok)
      say(
        `Checked: ${r.steps.length} steps, ${fixed(r.durationS, 1)} s; every step can be done from where the arm is.`,
        true,
      );
    else say(`Check: ${r.message.replace(/\.$/, '')}.`, false);
  });
  run.addEventListener('click', () => void start('Run', () => runner.run(program())));
  loop.addEventListener('click', () => void start('Loop', () => runner.run(program(), { loop: true })));
  step.addEventListener('click', () => void start('Step', () => runner.step(program())));
  stop.addEventListener('click', () => void runner.stop());

  // ------------------------------------------------------------ files and examples
  example.addEventListener('click', () => {
    setProgram(EXAMPLE_PROGRAMS[0]!);
    say(`Opened “${EXAMPLE_PROGRAMS[0]!.name}”.`, true);
  });
  clear.addEventListener('click', () => setProgram({ ...program(), steps: [] }));
  exportBtn.addEventListener('click', () => {
    download('arm3r-program.json', programToJson(program()), 'application/json');
    say('Exported arm3r-program.json.', true);
  });
  importer.onFile({
    tooLarge: (bytes) =>
      say(`The file was not loaded: it is ${bytes} bytes; a program is at most ${MAX_PROGRAM_CHARS}.`, false),
    load: (text, fileName) => {
      const r = parseProgram(text);
      if (!r.ok) return say(`The file was not loaded; nothing was changed: ${r.message}.`, false);
      setProgram(r.program);
      say(`Loaded “${r.program.name || fileName}”: ${r.program.steps.length} steps.`, true);
    },
  });

  app.store.subscribe((s, prev) => {
    if (s.program !== prev.program) renderList();
    if (s.program !== prev.program || s.job !== prev.job) showProgress();
  });
  runner.store.subscribe((s, prev) => {
    if (s.current !== prev.current || s.running !== prev.running || s.refused !== prev.refused) mark();
    // A long program is checked in the planner's worker, step by step: say how far it is.
    if (checking && s.checking && s.checking !== prev.checking && s.checking.done > 0)
      say(
        `${checking}: checking step ${Math.min(s.checking.done + 1, s.checking.total)} of ${s.checking.total}…`,
        true,
      );
    // The check passed once the first step starts: say so, and how to end it.
    if (starting && s.running && s.current !== null && s.current !== prev.current) {
      say(`${starting}: every step checked; running (Stop ends it).`, true);
      starting = null;
    }
    showProgress();
  });
  renderList();
  showProgress();
  return root;
}
