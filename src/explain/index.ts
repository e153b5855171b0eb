/** "How it was computed": the IK of eqs 13-23 and the DH matrices of eqs 2-8, as plain data. */
export { explainInverse } from './ik';
export type { Step, BranchExplanation, IkExplanation, ExplainOptions } from './ik';
export { explainForward, toRows } from './fk';
export type { FkExplanation, NamedMatrix, DhRow, Rows } from './fk';
export { num, term, degText, degTerm } from './format';
