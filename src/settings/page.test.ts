import { describe, expect, it } from 'vitest';
import { PAPER, deg } from '../arm';
import { DEFAULT_MOVE, type MoveRequest } from '../app/move';
import { PROGRAM_VERSION, type Program } from '../program/types';
import {
  applySettings,
  decodeShareFragment,
  encodeShareFragment,
  settingsFromJson,
  settingsToJson,
  toSettings,
  type Settings,
  type SettingsSink,
  type SettingsState,
} from '.';

const program: Program = { arm3r: 'program', version: PROGRAM_VERSION, name: 'none', steps: [] };

const stateWith = (settings: MoveRequest): SettingsState => ({
  arm: PAPER,
  q: [0, 0, 0],
  target: { x: 12, y: 10, phi: deg(90) },
  elbow: 'up',
  settings,
  vias: [],
  program,
  writingFont: 'arm3r',
  plan: null,
});

/** A sink that records the move request the settings set. */
function sink(state: SettingsState): SettingsSink & { requests: Partial<MoveRequest>[] } {
  const requests: Partial<MoveRequest>[] = [];
  return {
    requests,
    state,
    connection: null,
    setArm() {},
    setProgram() {},
    setWritingFont() {},
    setElbow() {},
    setSettings: (p) => void requests.push(p),
    setVias() {},
    setTarget() {},
    planJoints: async () => ({ ok: false }),
    setPlan() {},
    play: async () => {},
    planVias: async () => {},
    planned: async () => {},
  };
}

async function appliedFrom(s: Settings): Promise<Partial<MoveRequest>> {
  const to = sink(stateWith(DEFAULT_MOVE));
  await applySettings(to, s, false);
  expect(to.requests).toHaveLength(1);
  return to.requests[0]!;
}

describe('one move shape: the App’s MoveRequest through the settings file and the share link', () => {
  const moves: [string, MoveRequest][] = [
    ['the page’s default move', DEFAULT_MOVE],
    [
      'an LSPB Cartesian line with a cruise speed',
      { ...DEFAULT_MOVE, profile: 'lspb', space: 'cartesian', duration: 2.5, lspbV: 4 },
    ],
    [
      'a quintic with boundary conditions',
      {
        ...DEFAULT_MOVE,
        duration: 'auto',
        qd0: [deg(10), 0, deg(-5)],
        qdf: [0, deg(20), 0],
        qdd0: [deg(100), 0, 0],
        qddf: [0, 0, deg(-50)],
      },
    ],
  ];
  for (const [name, request] of moves) {
    it(`${name} comes back as the very same request, nulls and defaults included`, async () => {
      const saved = toSettings(stateWith(request));
      const file = settingsFromJson(settingsToJson(saved));
      if (!file.ok) throw new Error(file.errors.join('; '));
      // The document's move is the request itself (same fields, same nulls), beside where it goes.
      const { start: _s, target: _t, elbow: _e, vias: _v, throughVias: _tv, ...read } = file.settings.move!;
      expect(read).toEqual(request);
      expect(await appliedFrom(file.settings)).toEqual(request);
      const link = decodeShareFragment(encodeShareFragment(saved));
      if (link.kind !== 'ok') throw new Error(JSON.stringify(link));
      expect(await appliedFrom(link.settings)).toEqual(request);
    });
  }
});
