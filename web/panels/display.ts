/**
 * How the page is laid out for who is looking: projector mode for a teacher (large type, every
 * panel folded but the target pose, the views given most of the screen) and, on a phone, which of
 * the two views is shown.
 *
 * Projector mode is a toggle in the header, remembered in localStorage, and a URL parameter a
 * teacher can bookmark: `?projector=1` turns it on, `?projector=0` off (the address follows the
 * toggle, so bookmarking the page keeps the mode). Panels folded by projector mode open again as
 * they were when it is turned off. The `arm3r:display` event on document tells views to re-measure
 * their text (canvas labels follow the page's font size).
 */
const KEY = 'arm3r.display.projector';
const PARAM = 'projector';

function storage(): Storage | null {
  try {
    return window.localStorage;
  } catch {
    return null;
  }
}

/** From the address first (a bookmark), then what was remembered. */
function initialProjector(): boolean {
  const p = new URLSearchParams(location.search).get(PARAM);
  if (p !== null) return p !== '0' && p !== 'false' && p !== 'off';
  return storage()?.getItem(KEY) === '1';
}

/** Panels projector mode folded, with whether they were open before, to restore. */
const folded = new Map<HTMLDetailsElement, boolean>();

function foldPanels(on: boolean): void {
  if (on) {
    for (const d of document.querySelectorAll<HTMLDetailsElement>('#controls > details.panel')) {
      if (d.id === 'panel-pose') continue;
      folded.set(d, d.open);
      d.open = false;
    }
  } else {
    for (const [d, open] of folded) d.open = open;
    folded.clear();
  }
}

export function isProjector(): boolean {
  return document.documentElement.classList.contains('projector');
}

export function setProjector(on: boolean, options: { remember?: boolean } = {}): void {
  const changed = isProjector() !== on;
  document.documentElement.classList.toggle('projector', on);
  const btn = document.getElementById('projector-toggle');
  if (btn) {
    btn.setAttribute('aria-pressed', String(on));
    btn.title = on
      ? 'Projector mode is on: large type, panels folded. Press to return to the normal page.'
      : 'Projector mode: large type, panels folded, the views large (for a class)';
  }
  if (changed) foldPanels(on);
  if (options.remember ?? true) {
    storage()?.setItem(KEY, on ? '1' : '0');
    const url = new URL(location.href);
    if (on) url.searchParams.set(PARAM, '1');
    else url.searchParams.delete(PARAM);
    if (url.href !== location.href) history.replaceState(history.state, '', url.href);
  }
  if (changed) document.dispatchEvent(new Event('arm3r:display'));
}

/** Wire the header toggle and the phone's view switch; call once the panels are mounted. */
export function setupDisplay(): void {
  const btn = document.getElementById('projector-toggle');
  if (btn) {
    btn.hidden = false;
    btn.addEventListener('click', () => setProjector(!isProjector()));
  }
  setProjector(initialProjector(), { remember: false });

  const views = document.getElementById('views');
  const tabs = [...document.querySelectorAll<HTMLButtonElement>('.view-tabs button[data-view]')];
  for (const t of tabs)
    t.addEventListener('click', () => {
      if (!views) return;
      views.dataset.show = t.dataset.view;
      for (const o of tabs) o.setAttribute('aria-pressed', String(o === t));
    });
}
