/** Settings: schema and validation, JSON export/import, share links, saved settings. */
export {
  DEFAULT_SETTINGS,
  SPACES,
  MAX_VIAS,
  RULES,
  SETTINGS_FORMAT,
  SETTINGS_VERSION,
  PRESET_ID_LIST,
  DEFAULT_WRITING_FONT,
  defaultMove,
  presetIdOf,
  readSettingsDocument,
  readArmDocument,
  toDocument as settingsToDocument,
} from './schema';
export type {
  Space,
  SavedMove,
  Settings,
  SettingsDocument,
  SettingsResult,
  MoveDocument,
  ArmDocument,
  WritingSettings,
} from './schema';
export { settingsToJson, settingsFromJson, MAX_SETTINGS_CHARS } from './file';
export { toSettings, applySettings } from './page';
export type { SettingsState, SettingsSink } from './page';
export { DEFAULT_MOVE, type MoveRequest } from '../app/move';
export {
  encodeShareProgram,
  decodeShareProgram,
  shareProgramChars,
  MAX_SHARE_PROGRAM_CHARS,
} from './share-program';
export { encodeShareFragment, decodeShareFragment, isShareFragment, MAX_FRAGMENT_CHARS } from './share';
export type { ShareResult } from './share';
export { loadSettings, saveSettings, clearSettings, STORAGE_KEY } from './storage';
export type { KeyValueStore, LoadedSettings } from './storage';
