/**
 * Flashing the Arm3R firmware (or a student's own program) onto an Arduino Mega 2560 through its
 * STK500v2 bootloader, over any ByteTransport: Web Serial on a real board, the Virtual Arduino's
 * worker, a Node test's simulated board. docs/flashing.md describes the wire format and the steps.
 *
 *   const r = await flashImage(transport, hexText, { onProgress, signal, reset });
 *   if (!r.ok) show(r.failure.message);
 */
export { flashImage, imageBytes } from './flash';
export type { FlashOptions, FlashPhase, FlashProgress, FlashReport, FlashResult } from './flash';
export type { FailureKind, FlashFailure } from './failure';
export { ATMEGA2560, describeSignature, type ChipGeometry } from './device';
export { HexFormatError, parseIntelHex, type FlashImage, type HexLimits } from './intel-hex';
