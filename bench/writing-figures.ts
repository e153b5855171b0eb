/**
 * Figures of writing in each font at the default writing area, printed as a Markdown table:
 * `npx tsx bench/writing-figures.ts`. For each text, font and letter height (cap height, cm): the
 * line's width, the strokes, the planned time, and the plan's own bound on how far the modelled
 * pen strays from the strokes (maxDeviationCm; the tests check it against the samples), or why it
 * cannot be written. Planning is deterministic: the figures do not depend on the machine.
 */
import { PAPER } from '../src/arm';
import { DEFAULT_AREA, FONTS, layoutText, planWriting, type FontId } from '../src/writing';

const cases: [string, FontId, number][] = [
  ['0123456789', 'arm3r', 2],
  ['Hello, world! 42', 'arm3r', 1],
  ['Hello, world! 42', 'hershey', 1],
  ['Hello, world! 42', 'hershey', 1.5],
  ['Hello, world! 42', 'hershey', 2],
  ['the quick brown fox', 'hershey', 1],
];

console.log('| text | font | letters (cm) | line (cm) | strokes | time (s) | pen off the strokes (mm) |');
console.log('|---|---|---|---|---|---|---|');
for (const [text, font, h] of cases) {
  const area = { ...DEFAULT_AREA, height: 2 * h };
  const layout = layoutText(text, area, { charHeight: h }, FONTS[font]);
  const p = planWriting(PAPER, layout.strokes);
  const cells = p.ok
    ? [p.durationS.toFixed(1), `≤ ${(p.maxDeviationCm * 10).toFixed(3)}`]
    : ['-', `not written: ${p.message.split(':')[0]}`];
  console.log(
    `| ${text} | ${FONTS[font].name} | ${h} | ${layout.blockWidth.toFixed(1)} | ${layout.strokes.length} | ${cells.join(' | ')} |`,
  );
}
