/**
 * The page's default move as `arm3r plan` arguments: to the paper's goal (12 cm, 10 cm, 90 deg),
 * quintic in joint space over 2 s. The tests that compare the command line's CSV with the page's
 * (cli/plan.test.ts, e2e/cli.spec.ts) add where it starts from.
 */
export const PAGE_DEFAULT_MOVE: readonly string[] = [
  '--to',
  '12,10,90',
  '--profile',
  'quintic',
  '--duration',
  '2',
];
