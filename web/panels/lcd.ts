/**
 * The Virtual Arduino's 16x2 LCD, as the firmware draws it through its I2C backpack: two rows of
 * sixteen character cells, lit while the backlight is on. Pure view: give it the rows.
 */
import { h } from './dom';

export interface LcdView {
  readonly root: HTMLElement;
  show(rows: readonly string[] | null, backlight: boolean): void;
}

export function lcdView(columns = 16, rowCount = 2): LcdView {
  const rows = Array.from({ length: rowCount }, (_, r) =>
    h('div', { class: 'lcd-row', id: `lcd-row-${r + 1}` }),
  );
  const root = h('div', { class: 'lcd', id: 'lcd', role: 'img', 'aria-label': 'LCD (off)' }, ...rows);
  let last = '';
  return {
    root,
    show(text, backlight) {
      const lines = Array.from({ length: rowCount }, (_, r) =>
        (text?.[r] ?? '').padEnd(columns).slice(0, columns),
      );
      const key = `${backlight}|${text ? lines.join('\n') : ''}`;
      if (key === last) return;
      last = key;
      root.classList.toggle('lcd-off', !text);
      root.classList.toggle('lcd-lit', !!text && backlight);
      rows.forEach((row, r) => {
        row.textContent = lines[r]!;
      });
      root.setAttribute(
        'aria-label',
        text ? `LCD: ${lines.map((l) => l.trimEnd()).join(' / ')}` : 'LCD (off)',
      );
    },
  };
}
