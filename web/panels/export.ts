/**
 * Export panel: the planned trajectory as a CSV file (t, q, qd, qdd per joint, x, y, phi) for
 * MATLAB or a spreadsheet, in degrees or radians (the unit is in every column header). The CSV
 * is made by src/export, fetched with the first download (most visits never export, so it stays
 * out of the page's first load).
 */
import type { AngleUnit } from '../../src/export';
import { rowsOf } from '../../src/app/move-columns';
import type { App } from '../state/app';
import { h, segmented } from './dom';

function exportPanel(app: App): HTMLElement {
  let units: AngleUnit = 'deg';
  const seg = segmented<AngleUnit>(
    'Angles in',
    'csv-units',
    [
      { value: 'deg', label: 'degrees' },
      { value: 'rad', label: 'radians' },
    ],
    units,
    (v) => (units = v),
  );
  const button = h('button', { type: 'button', id: 'export-csv' }, 'Download CSV');
  const msg = h('p', { class: 'msg msg-note', id: 'export-msg', role: 'status' });
  const root = h('div', {}, seg.element, h('div', { class: 'row' }, button), msg);

  function sync(): void {
    const p = app.state.plan;
    button.disabled = !p;
    if (!p) msg.textContent = 'Plan a move first: the CSV holds the planned trajectory.';
    else if (msg.dataset.kind !== 'done')
      msg.textContent = `${p.traj.t.length} samples over ${+p.duration.toFixed(2)} s (${p.profile}, ${p.space} space).`;
  }
  button.addEventListener('click', async () => {
    const p = app.state.plan;
    if (!p) return;
    try {
      const { csvFileName, trajectoryCsv } = await import('../../src/export');
      const text = trajectoryCsv(app.state.arm, rowsOf(p.traj), { units });
      const name = csvFileName(p.profile, p.space, p.duration);
      const url = URL.createObjectURL(new Blob([text], { type: 'text/csv' }));
      const a = h('a', { href: url, download: name });
      document.body.append(a);
      a.click();
      a.remove();
      setTimeout(() => URL.revokeObjectURL(url), 1000);
      msg.className = 'msg msg-ok';
      msg.dataset.kind = 'done';
      msg.textContent = `Saved ${name}: ${p.traj.t.length} rows, angles in ${units === 'deg' ? 'degrees' : 'radians'}.`;
    } catch (e) {
      msg.className = 'msg msg-bad';
      msg.textContent = e instanceof Error ? e.message : String(e);
    }
  });
  app.store.subscribe((s, prev) => {
    if (s.plan !== prev.plan) {
      delete msg.dataset.kind;
      msg.className = 'msg msg-note';
      sync();
    }
  });
  sync();
  return root;
}

export function mountExportPanel(app: App): void {
  app.mountPanel({ id: 'export', title: 'Export CSV', body: exportPanel(app), order: 38, open: false });
}
