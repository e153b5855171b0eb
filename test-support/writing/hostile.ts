/**
 * Hostile and oversized writing inputs, shared by the unit tests (src/writing/*.test.ts) and the
 * benchmarks (bench/bounds.bench.ts): each is what issue 9 measured, made to about 1 MB (the SVG
 * importer's size cap) where the input is a file.
 */

/** Repeats `unit` to fill `bytes` characters after `head` (whole units only). */
const fill = (head: string, unit: string, bytes: number) =>
  head + unit.repeat(Math.floor((bytes - head.length) / unit.length));

const ONE_MB = 1_000_000;

/**
 * 1 MB SVG documents that cost the old importer seconds to minutes, or gave non-finite points,
 * each with what the importer must say (a regular expression of its message; null: it imports).
 */
export function hostileSvgs(): { name: string; svg: string; refused: RegExp | null }[] {
  const wrap = (body: string) => `<svg viewBox="0 0 10 10">${body}</svg>`;
  const inWrap = (unit: string, head = '', tail = '') =>
    wrap(fill(head, unit, ONE_MB - 40 - tail.length) + tail);
  return [
    { name: '<svg> then <a repeated', svg: fill('<svg>', '<a', ONE_MB), refused: /a tag is malformed/ },
    {
      name: '<? repeated',
      svg: fill('<svg>', '<?', ONE_MB),
      refused: /processing instruction .* not closed/,
    },
    { name: '<!-- repeated', svg: fill('<svg>', '<!--', ONE_MB), refused: /a comment is not closed/ },
    { name: 'closed comments then a line', svg: inWrap('<!-- c -->', '', '<line x2="1"/>'), refused: null },
    { name: 'empty groups past the element cap', svg: inWrap('<g/>'), refused: /more than 20000 elements/ },
    {
      name: 'entity references in an attribute',
      svg: inWrap('&amp;', '<desc x="', '"/><line x2="1"/>'),
      refused: null,
    },
    {
      name: 'path numbers past the point cap',
      svg: inWrap(' 1 1', '<path d="M0 0 L', '"/>'),
      refused: /would take at least \d+ points in all; at most 100000/,
    },
    {
      name: 'Z repeated past the point cap',
      svg: inWrap('z', '<path d="M0 0', '"/>'),
      refused: /at most 100000/,
    },
    {
      name: 'one 1 MB number',
      svg: inWrap('1', '<path d="M0 0 L', ' 0"/>'),
      refused: /longer than 40 characters/,
    },
    {
      name: 'polyline points past the cap',
      svg: inWrap('1,2 ', '<polyline points="', '"/>'),
      refused: /points left of the 100000 allowed in all/,
    },
    {
      name: 'nested scale(1e7) fifty times',
      svg: wrap('<g transform="scale(1e7)">'.repeat(50) + '<line x2="1"/>' + '</g>'.repeat(50)),
      refused: /multiply to a non-finite matrix/,
    },
    {
      name: 'width="1e300cm"',
      svg: '<svg width="1e300cm" viewBox="0 0 10 10"><line x2="10"/></svg>',
      refused: /width "1e300cm" is out of range/,
    },
  ];
}

/**
 * One <path> of `n` points (M then relative linetos in 0.1 units, as an optimiser writes them):
 * three periods of a sine across a viewBox n wide. At 100,000 points it is about 600 kB.
 */
export function densePathSvg(n: number): string {
  const y = (i: number) => Math.round(4000 * Math.sin((i / n) * 6 * Math.PI));
  const parts = ['M0 5000l'];
  for (let i = 1; i < n; i++) parts.push(` 1 ${(y(i) - y(i - 1)) / 10}`);
  return `<svg viewBox="0 0 ${n} 1000"><path d="${parts.join('')}"/></svg>`;
}
