/**
 * Saving settings in the browser's storage. Pure: the page passes `window.localStorage` (or
 * anything with getItem/setItem), tests pass a Map-backed fake.
 */
import { settingsFromJson, settingsToJson } from './file';
import { DEFAULT_SETTINGS, type Settings } from './schema';

/** The localStorage key; the version is in the key so a future format can live next to it. */
export const STORAGE_KEY = 'arm3r.settings.v1';

export interface KeyValueStore {
  getItem(key: string): string | null;
  setItem(key: string, value: string): void;
  removeItem(key: string): void;
}

export interface LoadedSettings {
  settings: Settings;
  /** Where they came from: saved settings, or the defaults. */
  source: 'saved' | 'default';
  /** Set when saved settings existed but were refused (they are left in storage untouched). */
  problem: string | null;
}

/** Loads the saved settings, or the defaults (with the reason) when there are none or they are bad. */
export function loadSettings(store: KeyValueStore | null): LoadedSettings {
  let text: string | null;
  try {
    text = store ? store.getItem(STORAGE_KEY) : null;
  } catch {
    return {
      settings: DEFAULT_SETTINGS,
      source: 'default',
      problem: 'the browser refused to read saved settings',
    };
  }
  if (text === null) return { settings: DEFAULT_SETTINGS, source: 'default', problem: null };
  const r = settingsFromJson(text);
  if (r.ok) return { settings: r.settings, source: 'saved', problem: null };
  return {
    settings: DEFAULT_SETTINGS,
    source: 'default',
    problem: `saved settings were ignored: ${r.errors.join('; ')}`,
  };
}

/** Saves settings; returns null on success or a message (storage full, disabled, ...). */
export function saveSettings(store: KeyValueStore | null, s: Settings): string | null {
  if (!store) return 'this browser has no storage for settings';
  try {
    store.setItem(STORAGE_KEY, settingsToJson(s));
    return null;
  } catch (e) {
    return `settings could not be saved (${e instanceof Error ? e.name : 'storage error'})`;
  }
}

/** Forgets the saved settings. */
export function clearSettings(store: KeyValueStore | null): void {
  try {
    store?.removeItem(STORAGE_KEY);
  } catch {
    // nothing saved is as good as nothing to remove
  }
}
