/**
 * The flash section of a board's panel: **Install Arm3R firmware**, a student's own `.hex` (with
 * the warning that it replaces Arm3R's firmware), a progress bar, Cancel, and what happened in
 * plain words. It drives a FlashController over whatever FlashTarget it is given, so the Virtual
 * Arduino's panel and the Web Serial panel show the same section.
 */
import { field, h } from '../panels/dom';
import type { FlashController, FlashJob, FlashState, FlashTarget } from './controller';

export interface FlashSectionOptions {
  /** The board to flash (asked at each click: the port may change). */
  readonly target: () => FlashTarget;
  /** Fetches the page's Arm3R image (Intel HEX text) and names it. */
  readonly arm3r: () => Promise<{ readonly name: string; readonly hex: string }>;
  /** Why flashing is not possible now (no board, a stream running), or null. */
  readonly blocked?: () => string | null;
  /** A prefix for element ids (e2e tests find them): "va" gives va-install, va-flash-msg, ... */
  readonly idPrefix: string;
}

/** The largest .hex accepted from a file (the flasher's parser takes at most 4 MiB of text). */
const MAX_FILE_BYTES = 4 * 1024 * 1024;

export interface FlashSection {
  readonly element: HTMLElement;
  /** The row of the Install button, for a target's own buttons. */
  readonly actions: HTMLElement;
  /** "Install Arm3R firmware", or "Update Arm3R firmware" when the board's is older. */
  setInstallLabel(text: string): void;
}

export function flashSection(ctrl: FlashController, opts: FlashSectionOptions): FlashSection {
  const id = (s: string) => `${opts.idPrefix}-${s}`;
  const install = h(
    'button',
    { type: 'button', class: 'primary', id: id('install') },
    'Install Arm3R firmware',
  );
  const file = h('input', { type: 'file', accept: '.hex,.ihx,.ihex', id: id('hex-file') });
  file.style.maxWidth = '100%'; // CSSOM, not an inline style attribute: the CSP allows it
  const warning = h(
    'p',
    { class: 'msg msg-note', id: id('hex-warning') },
    'Your own program replaces Arm3R’s firmware on the board: the page cannot drive the arm until you install Arm3R firmware again.',
  );
  const confirm = h('button', { type: 'button', id: id('hex-confirm') }, 'Install it');
  const dismiss = h('button', { type: 'button', id: id('hex-dismiss') }, 'Keep Arm3R');
  const ask = h(
    'div',
    { class: 'flash-ask', id: id('hex-ask'), hidden: true },
    warning,
    h('div', { class: 'row' }, confirm, dismiss),
  );
  const bar = h('progress', {
    id: id('flash-progress'),
    max: 1,
    value: 0,
    hidden: true,
    'aria-label': 'Flashing',
  });
  bar.style.flex = '1';
  const cancel = h('button', { type: 'button', id: id('flash-cancel'), hidden: true }, 'Cancel');
  const msg = h('p', { class: 'msg', id: id('flash-msg'), role: 'status' });
  const actions = h('div', { class: 'row' }, install);
  const root = h(
    'div',
    { class: 'flash', id: id('flash') },
    actions,
    field(
      'Or your own program (Intel HEX, from the Arduino IDE’s Export compiled binary; or drop it here)',
      file,
    ),
    ask,
    h('div', { class: 'row' }, bar, cancel),
    msg,
  );
  let chosen: FlashJob | null = null;

  const say = (text: string, kind: 'ok' | 'bad' | 'note' | '') => {
    msg.textContent = text;
    msg.className = kind ? `msg msg-${kind}` : 'msg';
  };

  const run = (job: FlashJob) => {
    const why = opts.blocked?.() ?? null;
    if (why) return say(why, 'bad');
    const target = opts.target();
    ctrl.install(target, job).catch((e: unknown) => say(e instanceof Error ? e.message : String(e), 'bad'));
  };

  install.addEventListener('click', () => {
    opts
      .arm3r()
      .then(({ name, hex }) => run({ name, image: hex, arm3r: true }))
      .catch((e: unknown) =>
        say(`Could not load the firmware image: ${e instanceof Error ? e.message : String(e)}`, 'bad'),
      );
  });

  /** A .hex from the file picker or dropped on the section: read, then the warning before it is written. */
  const offer = (f: File) => {
    if (ctrl.busy) return;
    if (f.size > MAX_FILE_BYTES) {
      say(
        `${f.name} is ${(f.size / 1048576).toFixed(1)} MB; an Intel HEX image for the Mega is at most 4 MB.`,
        'bad',
      );
      return;
    }
    f.text()
      .then((text) => {
        chosen = { name: f.name, image: text, arm3r: false };
        confirm.textContent = `Install ${f.name}`;
        ask.hidden = false;
        say('', '');
      })
      .catch((e: unknown) =>
        say(`Could not read ${f.name}: ${e instanceof Error ? e.message : String(e)}`, 'bad'),
      );
  };
  file.addEventListener('change', () => {
    const f = file.files?.[0];
    file.value = '';
    if (f) offer(f);
  });
  root.addEventListener('dragover', (ev) => {
    if (!ev.dataTransfer?.types.includes('Files')) return;
    ev.preventDefault(); // lets it be dropped here
    ev.dataTransfer.dropEffect = 'copy';
    root.classList.add('flash-drop');
  });
  root.addEventListener('dragleave', () => root.classList.remove('flash-drop'));
  root.addEventListener('drop', (ev) => {
    root.classList.remove('flash-drop');
    const f = ev.dataTransfer?.files[0];
    if (!f) return;
    ev.preventDefault(); // the browser would open the file instead
    offer(f);
  });
  confirm.addEventListener('click', () => {
    ask.hidden = true;
    if (chosen) run(chosen);
    chosen = null;
  });
  dismiss.addEventListener('click', () => {
    ask.hidden = true;
    chosen = null;
  });
  cancel.addEventListener('click', () => ctrl.cancel());

  const render = (s: FlashState) => {
    // What the flasher noticed on the way (a port that cannot reset the board) stays in sight.
    const noted = (text: string) => (s.kind !== 'idle' && s.notice ? `${text} Note: ${s.notice}` : text);
    const running = s.kind === 'running';
    install.disabled = running;
    file.disabled = running;
    bar.hidden = !running;
    cancel.hidden = !running;
    switch (s.kind) {
      case 'idle':
        return;
      case 'running': {
        const p = s.progress;
        if (!p || p.phase === 'sync') {
          bar.removeAttribute('value'); // indeterminate while it finds the bootloader
          say(noted(`Installing ${s.job.name}: resetting the board and talking to its bootloader…`), 'note');
          return;
        }
        // Writing is the first half of the bar, checking the second.
        const part = p.total > 0 ? p.done / p.total : 0;
        bar.value = p.phase === 'write' ? part / 2 : p.phase === 'verify' ? 0.5 + part / 2 : 1;
        const what = p.phase === 'write' ? 'writing' : p.phase === 'verify' ? 'checking' : 'starting it';
        const round = p.round > 1 ? ` (again: round ${p.round})` : '';
        say(
          noted(
            `Installing ${s.job.name}: ${what} ${Math.round(p.done / 1024)} of ${Math.round(p.total / 1024)} kB${round}…`,
          ),
          'note',
        );
        return;
      }
      case 'done': {
        const r = s.report;
        say(
          noted(
            `Installed ${s.job.name}: ${r.bytes.toLocaleString('en')} bytes written and checked in ${(r.ms.total / 1000).toFixed(1)} s` +
              (r.resends ? ` (${r.resends} ${r.resends === 1 ? 'message' : 'messages'} resent)` : '') +
              (s.job.arm3r ? '.' : '. It is running now; install Arm3R firmware to drive the arm again.') +
              (s.note ? ` ${s.note}` : ''),
          ),
          'ok',
        );
        return;
      }
      case 'failed':
        say(noted(s.failure.message), 'bad');
        return;
    }
  };
  render(ctrl.state);
  ctrl.subscribe(render);
  return {
    element: root,
    actions,
    setInstallLabel: (text) => {
      if (install.textContent !== text) install.textContent = text;
    },
  };
}
