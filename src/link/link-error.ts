/**
 * What a protocol session's parts share: its errors, a line's answer and its counts
 * (session.ts re-exports them).
 */
import type { Banner, Reply } from '../protocol';

export type LinkErrorKind =
  'closed' | 'reset' | 'timeout' | 'cancelled' | 'protocol' | 'no-banner' | 'bad-report';

/**
 * A line that could not be answered (the link closed, the board reset, ...), or a session that
 * could not start: 'no-banner' (nothing announced itself as the Arm3R firmware: another sketch,
 * an empty board; `heard` holds what came instead) or 'protocol' (`banner` is the board's).
 * 'bad-report': the board sent a line it cannot have sent (ProtocolSession, "Impossible reports").
 */
export class LinkError extends Error {
  constructor(
    readonly kind: LinkErrorKind,
    message: string,
    readonly detail: { readonly banner?: Banner; readonly heard?: readonly string[] } = {},
  ) {
    super(message);
    this.name = 'LinkError';
  }
}

/** The answer to one line: `ok` or a command error, with the data lines printed before it. */
export interface LineReply {
  readonly ok: boolean;
  /** The numbered line as sent (without line end). */
  readonly line: string;
  readonly reply: Extract<Reply, { kind: 'ok' } | { kind: 'error' }>;
  /** `[...]` lines received before the reply (data and messages), without CRC. */
  readonly data: readonly string[];
  /**
   * True when the reply itself was lost and the line is known accepted from a later reply (rule 3)
   * or a status report; q and r are then the last status report's, not the reply's.
   */
  readonly inferred?: boolean;
}

export interface SessionStats {
  /** Lines written (first sends and resends). */
  linesSent: number;
  /** Error replies received (transmission and command). */
  rejected: number;
  /** Lines written again after a transmission error or a stall. */
  resent: number;
  /** Received lines dropped because their CRC was wrong. */
  corrupt: number;
}
