import { describe, expect, it } from 'vitest';
import { PAPER, PAPER_PEN_HOLDER, deg } from '../../src/arm';
import {
  applySettings,
  decodeShareFragment,
  encodeShareFragment,
  settingsFromJson,
  settingsToDocument,
  settingsToJson,
  toSettings,
} from '../../src/settings';
import { App } from '../state/app';

const currentSettings = (app: App) => toSettings(app.state);

async function connectedApp() {
  const app = new App();
  await app.connect('simulated');
  return app;
}

describe('the settings panel’s mapping between the page state and settings', () => {
  it('reads the arm, the target, the elbow, the trajectory options and the start joints', async () => {
    const app = await connectedApp();
    app.setArm(PAPER_PEN_HOLDER);
    app.setElbow('up');
    app.setSettings({ profile: 'lspb', duration: 2.5, lspbV: deg(90) });
    app.setTarget({ x: 16, y: 10, phi: deg(45) });
    const s = currentSettings(app);
    expect(s.preset).toBe('paper-pen-holder');
    expect(s.arm).toBe(PAPER_PEN_HOLDER);
    expect(s.move).toMatchObject({
      start: [0, 0, 0],
      target: { x: 16, y: 10 },
      elbow: 'up',
      profile: 'lspb',
      space: 'joint',
      duration: 2.5,
      lspbV: deg(90),
      qd0: [0, 0, 0],
      vias: [],
    });
    // Zero boundary conditions (at rest) are left out of the document.
    expect(settingsToDocument(s).move).toMatchObject({ qd0DegPerS: null, qddfDegPerS2: null });
    await app.disconnect();
  });

  it('carries the Writing panel’s font: saved from the App, set back on another page by the file', async () => {
    const a = new App();
    expect(currentSettings(a).writing).toEqual({ font: 'arm3r' });
    a.setWritingFont('hershey');
    const r = settingsFromJson(settingsToJson(currentSettings(a)));
    if (!r.ok) throw new Error(r.errors.join('; '));
    const b = new App();
    await applySettings(b, r.settings, false);
    expect(b.state.writingFont).toBe('hershey');
    // Settings that name no font (older files, the share link) leave it as it is.
    const old = settingsFromJson(settingsToJson({ ...r.settings, writing: null }));
    if (!old.ok) throw new Error(old.errors.join('; '));
    await applySettings(b, old.settings, false);
    expect(b.state.writingFont).toBe('hershey');
  });

  it('a second page given the share link or the file plans the same move from the same start', async () => {
    const a = await connectedApp();
    a.setSettings({ profile: 'cubic', duration: 0.7 });
    a.setTarget({ x: 12, y: 10, phi: deg(90) });
    expect((await a.go()).ok).toBe(true); // the next move starts away from home
    a.setTarget({ x: 14, y: 8, phi: deg(60) });
    await a.planned();
    const planA = a.state.plan!;
    const settings = currentSettings(a);

    for (const received of [
      (() => {
        const r = decodeShareFragment(encodeShareFragment(settings));
        return r.kind === 'ok' ? r.settings : null;
      })(),
      (() => {
        const r = settingsFromJson(settingsToJson(settings));
        return r.ok ? r.settings : null;
      })(),
    ]) {
      expect(received).not.toBeNull();
      const b = await connectedApp();
      await applySettings(b, received!, true);
      const s = b.state;
      expect(s.arm).toBe(PAPER);
      s.q.forEach((v, j) => expect(v).toBeCloseTo(a.state.q[j]!, 3)); // driven to the start first
      expect(s.settings).toMatchObject({ profile: 'cubic', duration: 0.7 });
      expect(s.plan).not.toBeNull();
      s.plan!.to.forEach((v, j) => expect(v).toBeCloseTo(planA.to[j]!, 9));
      expect(s.plan!.duration).toBe(planA.duration);
      await b.disconnect();
    }
    await a.disconnect();
  });

  it('a move through via points comes back as a move through the same via points', async () => {
    const a = await connectedApp();
    a.setSettings({ duration: 1 });
    a.setVias([
      { x: 14, y: 8, phi: deg(60) },
      { x: 12, y: 10, phi: deg(90) },
    ]);
    const r = await a.planVias();
    expect(r.ok).toBe(true);
    const s = currentSettings(a);
    expect(s.move?.throughVias).toBe(true);
    const link = decodeShareFragment(encodeShareFragment(s));
    if (link.kind !== 'ok') throw new Error('link refused');
    const b = await connectedApp();
    await applySettings(b, link.settings, false);
    expect(b.state.vias).toHaveLength(2);
    expect(b.state.plan?.space).toBe('via');
    expect(b.state.plan!.duration).toBeCloseTo(a.state.plan!.duration, 9);
    await a.disconnect();
    await b.disconnect();
  });

  it('without driving, loading leaves the arm where it is', async () => {
    const app = await connectedApp();
    const r = decodeShareFragment('#v=1&arm=paper&from=10,-20,30&to=12,10,90&T=1');
    if (r.kind !== 'ok') throw new Error('link refused');
    await applySettings(app, r.settings, false);
    expect(app.state.q).toEqual([0, 0, 0]);
    expect(app.state.target).toEqual({ x: 12, y: 10, phi: deg(90) });
    await app.disconnect();
  });
});
