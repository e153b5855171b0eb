/**
 * The Arm3R wire protocol codec (docs/protocol.md): pure, byte-compatible with the firmware's
 * (firmware/arm3r), checked against the shared vectors in firmware/test/vectors.txt.
 */
export * from './constants';
export * from './crc';
export * from './commands';
export * from './replies';
export * from './units';
export * from './calibration';
