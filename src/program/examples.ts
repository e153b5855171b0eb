/**
 * Example programs. The paper's writing robot "moves to the desired position ... and another servo
 * motor is used to move the ball-pen up and down to write some numbers": here as a program a
 * student can open, run, step through and change.
 */
import { PROGRAM_VERSION, type Program } from './types';

/** The paper's writing demo: from home to above the paper, write “42”, and back home. */
export const PAPER_WRITING_DEMO: Program = Object.freeze({
  arm3r: 'program',
  version: PROGRAM_VERSION,
  name: 'The paper’s writing demo: write 42',
  steps: Object.freeze([
    { kind: 'home' },
    { kind: 'move', pose: { x: 12, y: 10, phi: 90 }, profile: 'quintic', duration: 2 },
    { kind: 'write', text: '42', x: 0, y: 17, height: 2 },
    { kind: 'wait', seconds: 1 },
    { kind: 'home', profile: 'lspb' },
  ]),
} as Program);

export const EXAMPLE_PROGRAMS: readonly Program[] = Object.freeze([PAPER_WRITING_DEMO]);
