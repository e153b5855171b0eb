/**
 * What a flashed program prints on its serial port, as text for a person to read, bounded: the
 * page's Virtual Arduino panel and `arm3r flash --virtual` show it (a student's own sketch has no
 * other way to be seen). Bytes are read as UTF-8 (what Serial.print of a string literal sends);
 * lines end in LF, CRLF or a lone CR; other control bytes and bytes that are not UTF-8 show as
 * U+FFFD. Only the last `maxLines` lines of at most `maxLineChars` characters each are kept, so
 * a program that prints for ever costs a bounded amount of memory, and each byte is handled a
 * bounded number of times (linear in what arrives).
 */

export interface ProgramOutputLimits {
  /** Lines kept (default 40). */
  readonly maxLines?: number;
  /** Characters kept of a line (default 200); the rest of a longer line is dropped, with '…'. */
  readonly maxLineChars?: number;
}

export class ProgramOutput {
  private readonly maxLines: number;
  private readonly maxLineChars: number;
  private readonly decoder = new TextDecoder('utf-8', { fatal: false });
  /** Finished lines, oldest first (at most maxLines). */
  private readonly lines: string[] = [];
  private current = '';
  private cut = false;
  private lastWasCr = false;
  /** Bytes received in all, and lines dropped off the top. */
  bytes = 0;
  dropped = 0;

  constructor(limits: ProgramOutputLimits = {}) {
    this.maxLines = limits.maxLines ?? 40;
    this.maxLineChars = limits.maxLineChars ?? 200;
  }

  push(bytes: Uint8Array): void {
    this.bytes += bytes.length;
    for (const ch of this.decoder.decode(bytes, { stream: true })) this.char(ch);
  }

  private char(ch: string): void {
    const c = ch.codePointAt(0)!;
    // CRLF is one line end: the LF after a CR was already counted.
    const wasCr = this.lastWasCr;
    this.lastWasCr = c === 13;
    if (c === 10 && wasCr) return;
    if (c === 10 || c === 13) {
      this.endLine();
      return;
    }
    const shown = c === 9 || (c >= 32 && c !== 127 && !(c >= 0x80 && c < 0xa0)) ? ch : '\ufffd';
    if (this.current.length < this.maxLineChars) this.current += shown;
    else this.cut = true;
  }

  private endLine(): void {
    this.lines.push(this.cut ? this.current + '…' : this.current);
    this.current = '';
    this.cut = false;
    if (this.lines.length > this.maxLines) {
      this.lines.shift();
      this.dropped++;
    }
  }

  /** Whether anything has arrived. */
  get empty(): boolean {
    return this.bytes === 0;
  }

  /** The kept lines, the unfinished one last (without a line end). */
  text(): string {
    const all = this.current || this.cut ? [...this.lines, this.current + (this.cut ? '…' : '')] : this.lines;
    return all.slice(-this.maxLines).join('\n');
  }
}
