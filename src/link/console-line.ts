/**
 * A line typed in the serial console (SerialLinkConnection.raw): what is refused before it is sent,
 * and what the connection must know once the board took it, read with src/protocol's parser as
 * the firmware reads the line (so `$c 1 ...` counts as `$C 1 ...`).
 */
import {
  clearFault,
  enable,
  getCalibration,
  getLimits,
  parseLine,
  restoreDefaults,
  save,
  type WireCommand,
} from '../protocol';

/** Why the console cannot send this line (in the page's words), or null. */
export function consoleLineError(text: string): string | null {
  if (!text) return 'Type a command first (for example $I, or M 9000 -9000 9000).';
  if (/^n\d/i.test(text) || text.includes('*'))
    return 'Type the command without a line number or checksum: the link adds “N<n>” and “*<crc>” itself.';
  if (text.length > 64)
    return `That line is ${text.length} characters; the board takes at most 64 before the link’s N/CRC framing.`;
  if (/[^\x20-\x7e]/.test(text)) return 'Only printable ASCII characters can be sent.';
  return null;
}

/** What a console line does that the connection tracks. */
export interface ConsoleLineEffect {
  /** `$L <j> ...` or `$R`: the board's joint limits change (asked again after it). */
  readonly limits: boolean;
  /** `$X`: the latch is cleared. */
  readonly clearsFault: boolean;
  /** `$C <j> ...` or `$R`: the calibration in use is no longer the stored one; `$S`: it is. */
  readonly calibration: 'unsaved' | 'saved' | null;
  /** `$E 1` / `$E 0`: the servos' new state. */
  readonly servos: boolean | null;
}

export function consoleLineEffect(text: string): ConsoleLineEffect {
  const p = parseLine(text);
  const cmd = p.ok ? p.command : null;
  const is = (c: WireCommand, ...fields: number[]) =>
    cmd !== null && cmd.word === c.word && (fields.length === 0 || fields.includes(cmd.args.length));
  return {
    limits: is(getLimits(), 4) || is(restoreDefaults()),
    clearsFault: is(clearFault()),
    calibration:
      is(getCalibration(), 4, 5) || is(restoreDefaults()) ? 'unsaved' : is(save()) ? 'saved' : null,
    servos: is(enable(true)) ? cmd!.args[0] !== 0 : null,
  };
}
