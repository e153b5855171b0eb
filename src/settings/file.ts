/**
 * Settings as JSON text: what the page writes to localStorage and to an exported file, and reads
 * back from either. Reading never throws and never trusts the text: oversized input is refused
 * before parsing, the parsed value is checked by {@link readSettingsDocument}.
 */
import { MAX_PROGRAM_CHARS } from '../program/validate';
import { readSettingsDocument, toDocument, type Settings, type SettingsResult } from './schema';

/**
 * Largest settings text accepted (UTF-16 code units): 64 Ki for the arm and the move (a real file
 * is about 1 kB) and a program file's own limit for the program it may carry.
 */
export const MAX_SETTINGS_CHARS = 64 * 1024 + MAX_PROGRAM_CHARS;

/** Settings as pretty-printed JSON (2-space indent, trailing newline). */
export function settingsToJson(s: Settings): string {
  return JSON.stringify(toDocument(s), null, 2) + '\n';
}

/** Reads settings from JSON text (a file's contents, a localStorage value). */
export function settingsFromJson(text: unknown): SettingsResult {
  if (typeof text !== 'string') return { ok: false, errors: ['settings must be JSON text'] };
  if (text.length > MAX_SETTINGS_CHARS) {
    return {
      ok: false,
      errors: [
        `the settings text is ${text.length} characters long; at most ${MAX_SETTINGS_CHARS} are accepted (a settings file is about 1 kB)`,
      ],
    };
  }
  if (text.trim() === '')
    return { ok: false, errors: ['the settings text is empty; expected a JSON object'] };
  let doc: unknown;
  try {
    doc = JSON.parse(text);
  } catch (e) {
    // The engine's message quotes a piece of the input; keep only the position it names.
    const at = e instanceof Error ? /position (\d+)/.exec(e.message) : null;
    const where = at ? ` (error at character ${at[1]})` : '';
    return {
      ok: false,
      errors: [`the settings are not valid JSON${where}; expected a settings file exported by Arm3R`],
    };
  }
  return readSettingsDocument(doc);
}
