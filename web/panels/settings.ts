/**
 * Settings panel: the arm (a preset or custom link lengths and limits), saved in this browser;
 * export and import as a JSON file; a share link carrying the arm and the planned move in the URL
 * fragment. Everything read from storage, a file or a URL goes through src/settings, which refuses
 * bad or hostile values with messages; messages are shown with textContent, never as HTML.
 *
 * At start-up (before the simulated arm connects) it applies, in order of precedence: a share link
 * in the URL, the saved settings, the defaults. A link's start pose is driven to once the
 * simulated arm is connected (never a real arm: that only connects on a click, later).
 */
import { PRESET_IDS, armJerk, type ArmModel, type PresetId } from '../../src/arm';
import {
  MAX_SETTINGS_CHARS,
  MAX_SHARE_PROGRAM_CHARS,
  PRESET_ID_LIST,
  decodeShareFragment,
  encodeShareFragment,
  loadSettings,
  presetIdOf,
  readArmDocument,
  saveSettings,
  settingsFromJson,
  settingsToJson,
  applySettings,
  toSettings,
  shareProgramChars,
  type KeyValueStore,
} from '../../src/settings';
import type { App } from '../state/app';
import { numberIn, parseField, type FieldSpec } from '../../src/app/fields';
import { R2D, field, fixed, h, numberInput } from './dom';
import { jsonImport } from './json-import';

/** The page's storage, or null where the browser refuses it (private mode, file://). */
function browserStorage(): KeyValueStore | null {
  try {
    return window.localStorage;
  } catch {
    return null;
  }
}

/** Save text as a file the browser downloads. */
export function download(name: string, text: string, type: string): void {
  const url = URL.createObjectURL(new Blob([text], { type }));
  const a = h('a', { href: url, download: name });
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 1000);
}

const LIMIT_LABELS = ['θ1', 'θ2', 'θ3'];

/** The custom arm's fields as the page names them, with the ranges src/settings allows. */
const LINK_SPEC = (i: number): FieldSpec => ({
  label: `a${i + 1}`,
  unit: 'cm',
  what: 'a link length',
  min: 0,
  minExclusive: true,
  max: 200,
});
const LIMIT_SPEC = (j: number, end: 'min' | 'max'): FieldSpec => ({
  label: `${LIMIT_LABELS[j]} ${end}`,
  unit: '°',
  what: 'an angle',
  min: -360,
  max: 360,
});
const SPEED_SPEC = (j: number): FieldSpec => ({
  label: `${LIMIT_LABELS[j]} servo speed`,
  unit: '°/s',
  what: 'a speed',
  min: 0,
  minExclusive: true,
  max: 3600,
});
const ACCEL_SPEC = (j: number): FieldSpec => ({
  label: `${LIMIT_LABELS[j]} servo acceleration`,
  unit: '°/s²',
  what: 'an acceleration',
  min: 0,
  minExclusive: true,
  max: 36000,
});
const JERK_SPEC = (j: number): FieldSpec => ({
  label: `${LIMIT_LABELS[j]} servo jerk`,
  unit: '°/s³',
  what: 'a jerk',
  min: 0,
  minExclusive: true,
  max: 3600000,
});

/**
 * A message of src/settings about the custom arm ("custom arm.limitsDeg[1][0] must be ...") in the
 * page's names ("θ2 min must be ..."), for what the field checks above do not catch.
 */
export function pageWording(message: string): string {
  return message
    .replace(/^custom arm\.name\b/, 'Name')
    .replace(/^custom arm\.linksCm\[(\d)\]/, (_, i: string) => `a${Number(i) + 1}`)
    .replace(
      /^custom arm\.limitsDeg\[(\d)\]\[(\d)\]/,
      (_, j: string, e: string) => `${LIMIT_LABELS[Number(j)]} ${e === '0' ? 'min' : 'max'}`,
    )
    .replace(
      /^custom arm\.maxSpeedDegPerS\[(\d)\]/,
      (_, j: string) => `${LIMIT_LABELS[Number(j)]} servo speed`,
    )
    .replace(
      /^custom arm\.maxAccelDegPerS2\[(\d)\]/,
      (_, j: string) => `${LIMIT_LABELS[Number(j)]} servo acceleration`,
    )
    .replace(
      /^custom arm\.maxJerkDegPerS3\[(\d)\]/,
      (_, j: string) => `${LIMIT_LABELS[Number(j)]} servo jerk`,
    )
    .replace(/^custom arm joint (\d) limits/, (_, j: string) => `${LIMIT_LABELS[Number(j) - 1]} limits`)
    .replace(/^custom arm: /, '')
    .replace(/ deg\/s\^3\b/g, ' °/s³')
    .replace(/ deg\/s\^2\b/g, ' °/s²')
    .replace(/ deg\/s\b/g, ' °/s')
    .replace(/ deg\b/g, '°');
}

export function settingsPanel(app: App, storage: KeyValueStore | null): HTMLElement {
  const root = h('div', { class: 'settings' });

  // ------------------------------------------------------------ arm
  const select = h('select', { id: 'settings-arm' });
  for (const id of PRESET_ID_LIST) select.append(h('option', { value: id }, PRESET_IDS[id].name));
  select.append(h('option', { value: 'custom' }, 'Custom…'));

  const name = h('input', { type: 'text', id: 'custom-name', maxlength: 40, autocomplete: 'off' });
  const links = [1, 2, 3].map((i) => numberInput({ id: `custom-a${i}`, min: 0, max: 200 }));
  const limits = [0, 1, 2].map((j) => [
    numberInput({ id: `custom-min${j + 1}`, min: -360, max: 360 }),
    numberInput({ id: `custom-max${j + 1}`, min: -360, max: 360 }),
  ]);
  // The servos' limits, which time scaling ("as fast as the servos allow") and writing respect.
  const speeds = [1, 2, 3].map((i) =>
    numberInput({ id: `custom-speed${i}`, min: 0, 'aria-label': `θ${i} servo speed (°/s)` }),
  );
  const accels = [1, 2, 3].map((i) =>
    numberInput({ id: `custom-accel${i}`, min: 0, 'aria-label': `θ${i} servo acceleration (°/s²)` }),
  );
  // The jerk limit: what the jerk-limited profile respects.
  const jerks = [1, 2, 3].map((i) =>
    numberInput({ id: `custom-jerk${i}`, min: 0, 'aria-label': `θ${i} servo jerk (°/s³)` }),
  );
  const applyArm = h('button', { type: 'button', id: 'custom-apply' }, 'Use this arm');
  // Each field's own message, under it; the field is marked invalid while it has one.
  const fieldMsgs = new Map<HTMLInputElement, HTMLElement>();
  const withMsg = (label: string, input: HTMLInputElement): HTMLElement => {
    const m = h('span', { class: 'msg msg-bad field-msg', id: `${input.id}-msg`, 'aria-live': 'polite' });
    input.setAttribute('aria-describedby', m.id);
    fieldMsgs.set(input, m);
    const f = field(label, input);
    f.append(m);
    return f;
  };
  const setFieldMsg = (input: HTMLInputElement, text: string) => {
    input.setAttribute('aria-invalid', String(text !== ''));
    fieldMsgs.get(input)!.textContent = text;
  };
  const custom = h(
    'fieldset',
    { class: 'custom-arm', id: 'custom-arm' },
    h('legend', {}, 'Custom arm (cm, degrees)'),
    h('div', { class: 'row' }, withMsg('Name', name)),
    h('div', { class: 'row' }, ...links.map((l, i) => withMsg(`a${i + 1} (cm)`, l))),
    ...limits.map(([lo, hi], j) =>
      h(
        'div',
        { class: 'row' },
        withMsg(`${LIMIT_LABELS[j]} min (°)`, lo!),
        withMsg(`${LIMIT_LABELS[j]} max (°)`, hi!),
      ),
    ),
    h('p', { class: 'custom-arm-group' }, 'Servo speed (°/s)'),
    h('div', { class: 'row' }, ...speeds.map((v, j) => withMsg(`${LIMIT_LABELS[j]}`, v))),
    h('p', { class: 'custom-arm-group' }, 'Servo acceleration (°/s²)'),
    h('div', { class: 'row' }, ...accels.map((v, j) => withMsg(`${LIMIT_LABELS[j]}`, v))),
    h('p', { class: 'custom-arm-group' }, 'Servo jerk (°/s³, for the jerk-limited profile)'),
    h('div', { class: 'row' }, ...jerks.map((v, j) => withMsg(`${LIMIT_LABELS[j]}`, v))),
    h('div', { class: 'row' }, applyArm),
  );

  const errors = h('ul', { class: 'msg msg-bad settings-errors', id: 'settings-errors', role: 'alert' });
  const status = h('p', { class: 'msg msg-ok', id: 'settings-status', role: 'status' });

  // ------------------------------------------------------------ file and link
  const exportBtn = h('button', { type: 'button', id: 'settings-export' }, 'Export JSON');
  const importer = jsonImport('settings-import', 'Settings file to import', MAX_SETTINGS_CHARS);
  const shareBtn = h('button', { type: 'button', id: 'settings-share' }, 'Copy share link');
  const shareBox = h('input', {
    type: 'text',
    id: 'settings-share-url',
    readonly: true,
    'aria-label': 'Share link',
    placeholder: 'the share link appears here',
  });

  root.append(
    h('div', { class: 'row' }, field('Arm', select)),
    custom,
    h('div', { class: 'row' }, exportBtn, importer.button, importer.input),
    h('div', { class: 'row' }, shareBtn),
    shareBox,
    errors,
    status,
    h(
      'p',
      { class: 'msg msg-note' },
      'Settings are saved in this browser. The share link carries the arm and the planned move.',
    ),
  );

  function showErrors(title: string, list: readonly string[]): void {
    status.textContent = '';
    errors.replaceChildren(h('li', {}, title), ...list.map((e) => h('li', {}, e)));
  }
  function showStatus(text: string): void {
    errors.replaceChildren();
    status.textContent = text;
  }

  function fillCustom(arm: ArmModel): void {
    for (const i of fieldMsgs.keys()) setFieldMsg(i, '');
    name.value = arm.name;
    links.forEach((l, i) => (l.value = String(arm.links[i])));
    limits.forEach(([lo, hi], j) => {
      lo!.value = fixed(arm.limits[j]![0] * R2D, 2).replace(/\.?0+$/, '');
      hi!.value = fixed(arm.limits[j]![1] * R2D, 2).replace(/\.?0+$/, '');
    });
    const deg = (v: number, digits: number) => fixed(v * R2D, digits).replace(/\.?0+$/, '');
    speeds.forEach((i, j) => (i.value = deg(arm.maxSpeed[j]!, 2)));
    accels.forEach((i, j) => (i.value = deg(arm.maxAccel[j]!, 1))); // 1718.9: fits its box
    jerks.forEach((i, j) => (i.value = deg(armJerk(arm)[j]!, 0)));
  }

  function syncArm(): void {
    const arm = app.state.arm;
    const id = presetIdOf(arm);
    select.value = id ?? 'custom';
    custom.hidden = id !== null;
    if (id === null || document.activeElement?.closest('#custom-arm') == null) fillCustom(arm);
  }

  select.addEventListener('change', () => {
    if (select.value === 'custom') {
      custom.hidden = false;
      fillCustom(app.state.arm);
      name.value = 'Custom arm';
      name.focus();
      return;
    }
    app.setArm(PRESET_IDS[select.value as PresetId]);
    showStatus(`Arm: ${app.state.arm.name}.`);
  });

  /** Each field checked on its own, its message under it; true when all are numbers in range. */
  function checkCustomFields(): boolean {
    let ok = true;
    const check = (input: HTMLInputElement, spec: FieldSpec) => {
      const r = parseField(input.value, spec);
      setFieldMsg(input, r.ok ? '' : `${r.message}.`);
      if (!r.ok) ok = false;
      return r.ok ? r.value : NaN;
    };
    links.forEach((l, i) => check(l, LINK_SPEC(i)));
    limits.forEach(([lo, hi], j) => {
      const a = check(lo!, LIMIT_SPEC(j, 'min'));
      const b = check(hi!, LIMIT_SPEC(j, 'max'));
      if (Number.isFinite(a) && Number.isFinite(b) && !(a < b)) {
        setFieldMsg(hi!, `${LIMIT_LABELS[j]} max must be more than its min (${a}°).`);
        ok = false;
      }
    });
    speeds.forEach((v, j) => check(v, SPEED_SPEC(j)));
    accels.forEach((v, j) => check(v, ACCEL_SPEC(j)));
    jerks.forEach((v, j) => check(v, JERK_SPEC(j)));
    setFieldMsg(name, name.value.trim() === '' ? 'Name is empty: give the arm a name.' : '');
    return ok && name.value.trim() !== '';
  }

  // A marked field is checked again as it is corrected.
  for (const i of fieldMsgs.keys())
    i.addEventListener('input', () => {
      if (i.getAttribute('aria-invalid') === 'true') checkCustomFields();
    });

  applyArm.addEventListener('click', () => {
    if (!checkCustomFields()) {
      showErrors('The arm was not changed: see the marked fields.', []);
      custom.querySelector<HTMLElement>('[aria-invalid="true"]')?.focus();
      return;
    }
    // The fields were checked above (checkCustomFields): each reads as a number.
    const num = (i: HTMLInputElement) => numberIn(i.value);
    const lim = limits.map(([lo, hi]) => [num(lo!), num(hi!)]);
    const doc = {
      name: name.value,
      linksCm: links.map(num),
      limitsDeg: lim,
      maxSpeedDegPerS: speeds.map(num),
      maxAccelDegPerS2: accels.map(num),
      maxJerkDegPerS3: jerks.map(num),
      // Home: all zeros where the range allows, else the nearer limit.
      homeDeg: lim.map(([lo, hi]) => Math.min(Math.max(0, lo!), hi!)),
    };
    const r = readArmDocument(doc, 'custom arm');
    if (!r.ok) {
      // What the per-field checks cannot see (the name's characters, the arm as a whole).
      const list = r.errors.map(pageWording);
      if (list.some((e) => e.startsWith('Name ')))
        setFieldMsg(name, list.find((e) => e.startsWith('Name '))! + '.');
      showErrors('The arm was not changed:', list);
      return;
    }
    app.setArm(r.arm);
    showStatus(`Arm: ${r.arm.name}.`);
  });

  exportBtn.addEventListener('click', () => {
    download('arm3r-settings.json', settingsToJson(toSettings(app.state)), 'application/json');
    showStatus('Exported arm3r-settings.json.');
  });

  importer.onFile({
    tooLarge: (bytes) =>
      showErrors('The file was not loaded:', [
        `it is ${bytes} bytes; a settings file is at most ${MAX_SETTINGS_CHARS} bytes`,
      ]),
    load: async (text) => {
      const r = settingsFromJson(text);
      if (!r.ok) {
        showErrors('The file was not loaded; nothing was changed:', r.errors);
        return;
      }
      await applySettings(app, r.settings, false);
      showStatus('Settings loaded from the file.');
    },
  });

  shareBtn.addEventListener('click', async () => {
    const settings = toSettings(app.state);
    const fragment = encodeShareFragment(settings);
    const url = location.href.split('#')[0] + fragment;
    history.replaceState(null, '', fragment);
    shareBox.value = url;
    const program = settings.program;
    const left =
      program && program.steps.length > 0 && !fragment.includes('&prog=')
        ? ` The program was left out: it would take ${shareProgramChars(program)} characters, a link carries at most ${MAX_SHARE_PROGRAM_CHARS}; share it with Export JSON in the Program panel.`
        : '';
    try {
      await navigator.clipboard.writeText(url);
      showStatus(`Share link copied to the clipboard.${left}`);
    } catch {
      shareBox.select();
      showStatus(`Copy the share link from the box above (the browser did not allow copying).${left}`);
    }
  });

  // ------------------------------------------------------------ start-up and saving
  function loadFromLink(fragment: string): boolean {
    const r = decodeShareFragment(fragment);
    if (r.kind === 'none') return false;
    if (r.kind === 'error') {
      showErrors('The share link was refused; nothing was loaded from it:', r.errors);
      app.reportError(`The share link was refused: ${r.errors[0]}`);
      return false;
    }
    const s = r.settings;
    void applySettings(app, s, false).then(() => {
      // The start pose is reached once the simulated arm is connected: now, if it already is (the
      // first apply waits for its plan, which the arm's connection may have overtaken), else at
      // the first change that finds it connected.
      if (!s.move?.start) return;
      const drive = (st: typeof app.state): boolean => {
        if (st.link.state === 'disconnected') return false;
        if (st.connectionId === 'simulated')
          void applySettings(app, s, true).catch((e: unknown) => app.reportError(e));
        return true;
      };
      if (drive(app.state)) return;
      const unsubscribe = app.store.subscribe((st) => {
        if (drive(st)) unsubscribe();
      });
    });
    showStatus(`Loaded the arm and the move${s.program ? ' and the program' : ''} from the share link.`);
    return true;
  }

  if (!loadFromLink(location.hash)) {
    const saved = loadSettings(storage);
    if (saved.problem) showErrors('Saved settings were not used:', [saved.problem]);
    if (saved.source === 'saved') void applySettings(app, saved.settings, false);
  }
  window.addEventListener('hashchange', () => {
    if (location.hash !== encodeShareFragment(toSettings(app.state))) loadFromLink(location.hash);
  });

  let saveTimer: ReturnType<typeof setTimeout> | null = null;
  const save = (): void => {
    if (saveTimer) clearTimeout(saveTimer);
    saveTimer = null;
    const why = saveSettings(storage, toSettings(app.state));
    if (why) showErrors('Settings were not saved:', [why]);
  };
  // A change saved within the debounce is not lost to a reload or a closed tab.
  window.addEventListener('pagehide', () => {
    if (saveTimer) save();
  });
  app.store.subscribe((s, prev) => {
    if (s.arm !== prev.arm) syncArm();
    if (
      s.arm !== prev.arm ||
      s.target !== prev.target ||
      s.elbow !== prev.elbow ||
      s.settings !== prev.settings ||
      s.vias !== prev.vias ||
      s.program !== prev.program ||
      s.writingFont !== prev.writingFont
    ) {
      if (saveTimer) clearTimeout(saveTimer);
      saveTimer = setTimeout(save, 300);
    }
  });
  syncArm();
  return root;
}

export function mountSettingsPanel(app: App): void {
  const body = settingsPanel(app, browserStorage());
  const details = app.mountPanel({ id: 'settings', title: 'Settings', body, order: 50, open: false });
  // A refused share link or unusable saved settings: open the panel so the message is seen.
  if (body.querySelector('#settings-errors')?.childElementCount) details.open = true;
}
