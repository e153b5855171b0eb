/**
 * The Writing panel's font in the settings: saved with them (a reload keeps it) and in the settings
 * file; settings saved before it was kept read as before; a bad value is refused naming the field
 * and the fonts allowed.
 */
import { describe, expect, it } from 'vitest';
import { FONTS } from '../writing/font';
import { PROGRAM_FONTS } from '../program/types';
import {
  DEFAULT_SETTINGS,
  DEFAULT_WRITING_FONT,
  STORAGE_KEY,
  loadSettings,
  saveSettings,
  settingsFromJson,
  settingsToJson,
  type KeyValueStore,
  type Settings,
} from './index';

const hershey: Settings = { ...DEFAULT_SETTINGS, writing: { font: 'hershey' } };
const docOf = (s: Settings) => JSON.parse(settingsToJson(s)) as Record<string, unknown>;
const withWriting = (writing: unknown) => JSON.stringify({ ...docOf(DEFAULT_SETTINGS), writing });

describe('settings with the Writing panel font', () => {
  it('round-trips the font through the settings JSON, as "writing": { "font" }', () => {
    expect(docOf(hershey).writing).toEqual({ font: 'hershey' });
    const r = settingsFromJson(settingsToJson(hershey));
    expect(r.ok && r.settings.writing).toEqual({ font: 'hershey' });
    expect(docOf(hershey).version).toBe(1);
  });

  it('comes back from the browser’s storage (a reload keeps it)', () => {
    const map = new Map<string, string>();
    const store: KeyValueStore = {
      getItem: (k) => map.get(k) ?? null,
      setItem: (k, v) => void map.set(k, v),
      removeItem: (k) => void map.delete(k),
    };
    expect(saveSettings(store, hershey)).toBeNull();
    expect(JSON.parse(map.get(STORAGE_KEY)!).writing).toEqual({ font: 'hershey' });
    const loaded = loadSettings(store);
    expect(loaded.source).toBe('saved');
    expect(loaded.settings.writing).toEqual({ font: 'hershey' });
  });

  it('writes the default font too (a file exported with ours sets it back), and reads settings without one as before', () => {
    expect(DEFAULT_WRITING_FONT).toBe('arm3r');
    const ours = settingsFromJson(settingsToJson({ ...DEFAULT_SETTINGS, writing: { font: 'arm3r' } }));
    expect(ours.ok && ours.settings.writing).toEqual({ font: 'arm3r' });
    // Settings from before the font was kept: no "writing", read as they were.
    const doc = docOf(DEFAULT_SETTINGS);
    expect(Object.keys(doc)).toEqual(['format', 'version', 'arm', 'move']);
    const r = settingsFromJson(JSON.stringify(doc));
    expect(r.ok && r.settings).toEqual(DEFAULT_SETTINGS);
    const none = settingsFromJson(withWriting(null));
    expect(none.ok && none.settings).toEqual(DEFAULT_SETTINGS);
  });

  it('reads every font the Writing panel offers', () => {
    expect([...PROGRAM_FONTS].sort()).toEqual(Object.keys(FONTS).sort());
    for (const font of PROGRAM_FONTS) {
      const r = settingsFromJson(withWriting({ font }));
      expect(r.ok && r.settings.writing).toEqual({ font });
    }
  });

  it.each([
    [
      'an unknown font',
      { font: 'comic' },
      /^settings\.writing\.font must be one of arm3r, hershey; got "comic"$/,
    ],
    ['no font', {}, /^settings\.writing\.font must be one of arm3r, hershey; got nothing$/],
    [
      'a font that is not text',
      { font: 3 },
      /^settings\.writing\.font must be one of arm3r, hershey; got 3$/,
    ],
    [
      'a long text',
      { font: 'x'.repeat(5000) },
      /^settings\.writing\.font must be one of arm3r, hershey; got a 5000-character string$/,
    ],
    [
      'an unknown field',
      { font: 'hershey', size: 3 },
      /^settings\.writing has an unknown field "size"; allowed fields are font$/,
    ],
    [
      'a bare font name',
      'hershey',
      /^settings\.writing must be an object \{ "font": one of arm3r, hershey \}, or null; got "hershey"$/,
    ],
  ])('refuses %s, naming the field and the fonts allowed', (_, writing, message) => {
    const r = settingsFromJson(withWriting(writing));
    expect(r.ok).toBe(false);
    expect(!r.ok && r.errors.join('\n')).toMatch(message);
  });
});
