/**
 * "Import JSON…" as the Program and Settings panels show it: a button that opens the browser's
 * file chooser through a hidden file input (a native file input looks different in every browser
 * and cannot be labelled as a button), and the chosen file read as text, a file larger than the
 * panel allows refused before it is read.
 */
import { h } from './dom';

export interface JsonImport {
  readonly button: HTMLButtonElement;
  readonly input: HTMLInputElement;
  /**
   * What to do with each file chosen: `load` its text, or `tooLarge` with its size in bytes when
   * it is over `maxBytes` (nothing is read then).
   */
  onFile(handlers: {
    readonly tooLarge: (bytes: number) => void;
    readonly load: (text: string, fileName: string) => void | Promise<void>;
  }): void;
}

/**
 * @param id the input's id; the button's is `${id}-button`
 * @param label the input's accessible name ("Program file to import")
 * @param maxBytes the largest file read
 */
export function jsonImport(id: string, label: string, maxBytes: number): JsonImport {
  const input = h('input', {
    type: 'file',
    id,
    accept: 'application/json,.json',
    class: 'visually-hidden',
    tabindex: -1,
    'aria-label': label,
  });
  const button = h('button', { type: 'button', id: `${id}-button` }, 'Import JSON…');
  button.addEventListener('click', () => input.click());
  return {
    button,
    input,
    onFile: ({ tooLarge, load }) =>
      input.addEventListener('change', async () => {
        const file = input.files?.[0];
        input.value = ''; // so choosing the same file again is a change again
        if (!file) return;
        if (file.size > maxBytes) return tooLarge(file.size);
        await load(await file.text(), file.name);
      }),
  };
}
