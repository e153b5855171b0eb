/**
 * Programs: steps the arm runs in order (move, joints, line, via, pen, wait, write, home), in page
 * units (cm, degrees, s), read from JSON with bounds (validate.ts), planned and checked as a whole
 * before anything moves, and compiled to the App's jobs (check.ts).
 */
export type {
  Program,
  Step,
  StepKind,
  PagePose,
  Timing,
  MoveStep,
  JointsStep,
  LineStep,
  ViaStep,
  PenStep,
  WaitStep,
  WriteStep,
  HomeStep,
} from './types';
export { PROGRAM_VERSION, STEP_KINDS } from './types';
export type { ProgramParse, StepParse } from './validate';
export {
  parseProgram,
  parseStep,
  emptyProgram,
  programToJson,
  MAX_PROGRAM_CHARS,
  MAX_STEPS,
  MAX_VIA_POINTS,
  MAX_TEXT_CHARS,
  MAX_NAME_CHARS,
  MAX_WAIT_S,
  MAX_PROGRAM_S,
  MAX_PROGRAM_SAMPLES,
} from './validate';
export type { CheckOptions, CheckedStep, CompiledStep, ProgramCheck, StepCompile } from './check';
export { checkProgram, compileStep, stepLabel, WAIT_PERIOD_S, DEFAULT_LETTER_CM } from './check';
export { PAPER_WRITING_DEMO, EXAMPLE_PROGRAMS } from './examples';
export type { EditResult } from './edit';
export { insertStep, replaceStep, moveStep, duplicateStep, deleteStep } from './edit';
export type { TeachKind } from './teach';
export { teachStep, pagePoseOf, elbowOf, TEACH_KINDS } from './teach';
