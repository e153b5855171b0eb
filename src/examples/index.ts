/** The paper's figures as data: profiles (Figs 6-9), poses (Figs 10, 11, 13), moves (Figs 14-15). */
export { EXAMPLES, PAPER_AS_PRINTED, exampleById, exampleSettings } from './paper';
export type { Example, ProfileExample, PoseExample, MoveExample, ProfileSeries } from './paper';
export { profileCurves } from './profiles';
export type { ProfileCurve, ProfileFacts } from './profiles';
