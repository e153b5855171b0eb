/**
 * The line splitter: bytes in whatever chunks they arrive, out as complete lines.
 *
 * A line ends at LF or CR (the firmware sends LF; CR LF gives an empty line, which is dropped).
 * Bytes are taken one for one as characters (the protocol is ASCII, and the CRC is over bytes, so
 * a damaged byte must stay one character for the CRC to catch it). A run of more than `maxLength`
 * bytes without a line end (a wrong baud rate, binary noise) is cut and reported as one overlong
 * line so the buffer cannot grow without bound.
 */
export class LineSplitter {
  private buf = '';

  constructor(
    private readonly onLine: (line: string) => void,
    private readonly maxLength = 512,
  ) {}

  push(bytes: Uint8Array): void {
    for (const b of bytes) {
      if (b === 10 || b === 13) {
        const line = this.buf;
        this.buf = '';
        if (line.length) this.onLine(line);
      } else {
        this.buf += String.fromCharCode(b);
        if (this.buf.length > this.maxLength) {
          const line = this.buf;
          this.buf = '';
          this.onLine(line);
        }
      }
    }
  }

  /** Drops a partial line (after a reset or a reconnect). */
  clear(): void {
    this.buf = '';
  }
}
