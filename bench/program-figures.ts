/**
 * Figures of programs, printed as Markdown: `npx tsx bench/program-figures.ts`. Sizes of a program
 * as a file, in the share link and in the settings (deterministic), the plan of the paper's
 * writing demo from home (deterministic), and how long checking it takes on this machine (the
 * median of 9 runs; the only figure that depends on the machine and its load).
 */
import { PAPER } from '../src/arm';
import { checkProgram } from '../src/program/check';
import { PAPER_WRITING_DEMO } from '../src/program/examples';
import { teachStep } from '../src/program/teach';
import type { Program } from '../src/program/types';
import { emptyProgram, programToJson } from '../src/program/validate';
import { DEFAULT_SETTINGS, encodeShareFragment, encodeShareProgram, settingsToJson } from '../src/settings';

const taught = (n: number): Program => ({
  ...emptyProgram(`${n} taught poses`),
  // Poses a student teaches: two decimals in cm and degrees, on the elbow-up branch.
  steps: Array.from({ length: n }, (_, i) =>
    teachStep(PAPER, [0.3 + (i % 7) * 0.17, -0.4 - (i % 5) * 0.13, 0.2 + (i % 3) * 0.21], 'move'),
  ),
});

/** The most taught moves a share link carries. */
let fits = 0;
while (encodeShareProgram(taught(fits + 1)) !== null) fits++;

console.log(
  '| program | steps | file (chars) | `prog` in the link (chars) | whole link (chars) | settings file (chars) |',
);
console.log('|---|---|---|---|---|---|');
for (const p of [PAPER_WRITING_DEMO, taught(10), taught(fits)]) {
  const s = { ...DEFAULT_SETTINGS, program: p };
  console.log(
    `| ${p.name} | ${p.steps.length} | ${programToJson(p).length} | ${encodeShareProgram(p)!.length} | ${encodeShareFragment(s).length} | ${settingsToJson(s).length} |`,
  );
}
console.log(`\nA link carries at most ${fits} taught moves (${taught(fits + 1).steps.length} do not fit).\n`);

const c = checkProgram(PAPER, PAPER_WRITING_DEMO, { start: PAPER.home, pen: 'up' });
if (!c.ok) throw new Error(c.message);
console.log('| step | planned (s) | setpoints |');
console.log('|---|---|---|');
for (const s of c.steps)
  console.log(`| ${s.index + 1}. ${s.label} | ${s.durationS.toFixed(2)} | ${s.samples} |`);
console.log(`| all | ${c.durationS.toFixed(2)} | |`);

const times: number[] = [];
for (let i = 0; i < 9; i++) {
  const t0 = performance.now();
  checkProgram(PAPER, PAPER_WRITING_DEMO, { start: PAPER.home, pen: 'up' });
  times.push(performance.now() - t0);
}
times.sort((a, b) => a - b);
console.log(
  `\nChecking the demo: median ${times[4]!.toFixed(0)} ms of 9 (min ${times[0]!.toFixed(0)}, max ${times[8]!.toFixed(0)}).`,
);
