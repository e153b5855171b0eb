/**
 * A byte transport: what the protocol session needs from a link, whatever carries the bytes
 * (Web Serial, the Virtual Arduino's UART in a worker, a test's simulated board).
 *
 * - `write(bytes)` resolves when the bytes are handed to the link; the session never has two
 *   writes outstanding (it queues them), but a transport must not rely on that.
 * - `onData` receives bytes in whatever chunks the link delivers them (a reply may arrive split
 *   across several chunks, several replies in one chunk).
 * - `onClose` is called once, when the link ends by itself (unplugged, worker died) with the reason
 *   in plain words, or with null after close().
 * - `close()` ends the link in order; safe to call twice.
 */
export interface ByteTransport {
  write(bytes: Uint8Array): Promise<void>;
  onData(listener: (bytes: Uint8Array) => void): () => void;
  onClose(listener: (reason: string | null) => void): () => void;
  close(): Promise<void>;
}

/**
 * Listener plumbing for transports: data that arrives before anyone listens is kept and delivered
 * to the first listener (so no banner is lost between opening and subscribing), and close is
 * reported once.
 */
export class TransportEvents {
  private readonly data = new Set<(b: Uint8Array) => void>();
  private readonly closed = new Set<(r: string | null) => void>();
  private early: Uint8Array[] = [];
  private ended: { reason: string | null } | null = null;

  emitData(bytes: Uint8Array): void {
    if (this.ended) return;
    if (this.data.size === 0) this.early.push(bytes);
    else for (const l of [...this.data]) l(bytes);
  }

  emitClose(reason: string | null): void {
    if (this.ended) return;
    this.ended = { reason };
    for (const l of [...this.closed]) l(reason);
  }

  get isClosed(): boolean {
    return this.ended !== null;
  }

  onData(listener: (b: Uint8Array) => void): () => void {
    this.data.add(listener);
    const early = this.early;
    this.early = [];
    for (const b of early) listener(b);
    return () => this.data.delete(listener);
  }

  onClose(listener: (r: string | null) => void): () => void {
    if (this.ended) {
      const r = this.ended.reason;
      queueMicrotask(() => listener(r));
      return () => undefined;
    }
    this.closed.add(listener);
    return () => this.closed.delete(listener);
  }
}

/** ASCII text to bytes (the protocol is ASCII; other characters become '?'). */
export function asciiBytes(text: string): Uint8Array {
  const b = new Uint8Array(text.length);
  for (let i = 0; i < text.length; i++) {
    const c = text.charCodeAt(i);
    b[i] = c < 0x80 ? c : 0x3f;
  }
  return b;
}
