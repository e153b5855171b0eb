/**
 * What a student's own program prints on its serial port, shown under the flash section after it
 * is installed (the Virtual Arduino's panel): the port is opened as the Arduino IDE's Serial
 * Monitor opens it (which resets the board, so the program starts again and its first lines are
 * seen), and the text is shown as it comes, bounded by src/flash/program-output.ts (the last 40
 * lines). It stops when anything else opens the port (the page's link, the next flash). The text
 * model is fetched with the first program watched (it stays out of the page's first load); bytes
 * that come before it has loaded are kept and given to it in order.
 */
import type { ByteTransport } from '../../src/link/transport';
import type { ProgramOutput } from '../../src/flash/program-output';
import { h } from '../panels/dom';

export interface ProgramOutputView {
  readonly element: HTMLElement;
  /** Shows what `name` prints on `transport` (until the transport closes). */
  watch(name: string, transport: ByteTransport): void;
  /** Hides the view (a new flash starts). */
  clear(): void;
}

/** Text updates are coalesced to at most one per this many ms (a program may print non-stop). */
const RENDER_MS = 100;

export function programOutputView(idPrefix: string): ProgramOutputView {
  const note = h('p', { class: 'msg msg-note', id: `${idPrefix}-output-note` });
  const text = h('pre', { class: 'program-output', id: `${idPrefix}-output`, 'aria-live': 'polite' });
  const element = h('div', { id: `${idPrefix}-output-view`, hidden: true }, note, text);
  let stop: (() => void) | null = null;

  const clear = () => {
    stop?.();
    stop = null;
    element.hidden = true;
    text.textContent = '';
  };

  return {
    element,
    clear,
    watch(name, transport) {
      clear();
      let out: ProgramOutput | null = null;
      let early: Uint8Array[] | null = [];
      let timer: ReturnType<typeof setTimeout> | null = null;
      const render = () => {
        timer = null;
        text.textContent = !out || out.empty ? '(nothing yet)' : out.text();
      };
      void import('../../src/flash/program-output').then(({ ProgramOutput }) => {
        out = new ProgramOutput();
        for (const b of early ?? []) out.push(b);
        early = null;
        render();
      });
      note.textContent =
        `What ${name} prints on its serial port (the last 40 lines), read as the Arduino IDE’s ` +
        'Serial Monitor reads it: opening the port restarted the program.';
      render();
      element.hidden = false;
      const offData = transport.onData((b) => {
        // The transport may reuse its buffer: keep a copy until the text model has loaded.
        if (early) early.push(b.slice());
        else out?.push(b);
        timer ??= setTimeout(render, RENDER_MS);
      });
      const offClose = transport.onClose(() => {
        if (timer !== null) clearTimeout(timer);
        render();
        note.textContent = `What ${name} printed on its serial port (the last 40 lines), until the port was used for something else.`;
        stop = null;
      });
      stop = () => {
        offData();
        offClose();
        if (timer !== null) clearTimeout(timer);
        void transport.close();
      };
    },
  };
}
