/**
 * The writing refusals a person reads, in a module of their own (plain functions on plain data,
 * nothing else), so the page's main bundle can word them with its own field names without the
 * planner, which runs in the planning worker.
 */

/** What the reach check found, as a refusal needs it (a ReachReport has these). */
export interface ReachSummary {
  /** The characters with a stroke out of reach (position, 0-based, and the character), in order. */
  readonly chars: readonly { readonly index: number; readonly text: string }[];
  readonly charCount: number;
  /** Indices of the strokes out of reach. */
  readonly badStrokes: readonly number[];
  readonly strokeCount: number;
}

/** How many different characters a refusal names; the rest are counted ("and 4 more"). */
export const REACH_NAMED = 5;

/** What a refusal suggests when the caller does not name its own controls. */
export const REACH_REMEDY = 'move the text or make the letters smaller';

const quoted = (c: string) => `'${c}'`;

/** "'A'", "'A' and 'B'", "'A', 'B' and 'C'", "'A', 'B', ..., 'E' and 3 more". */
function listOf(texts: readonly string[]): string {
  const named = texts.slice(0, REACH_NAMED).map(quoted);
  const more = texts.length - named.length;
  if (more > 0) return `${named.join(', ')} and ${more} more`;
  return named.length <= 1 ? named.join('') : `${named.slice(0, -1).join(', ')} and ${named.at(-1)}`;
}

/**
 * One sentence, in the words of the page rather than the planner's (no pen angle, stroke numbers
 * or link lengths): which characters are out of the arm's reach, or how many lines of a drawing,
 * and what to do about it (`remedy`: the caller's own controls, "move it with Area centre x and y,
 * or ..."). Starts in lower case, to follow "Cannot write this: ".
 */
export function reachSentence(r: ReachSummary, remedy: string = REACH_REMEDY): string {
  const n = r.chars.length;
  if (n > 0 && n === r.charCount)
    return `the arm cannot reach ${n === 1 ? listOf([r.chars[0]!.text]) : 'the text'} where it is; ${remedy}`;
  if (n > 0) {
    // Each different character once, in the order they come (the N of ANNA once).
    const texts = [...new Set(r.chars.map((c) => c.text))];
    return `the arm cannot reach ${listOf(texts)} (${n} of the ${r.charCount} characters) where ${n === 1 ? 'it is' : 'they are'}; ${remedy}`;
  }
  const k = r.badStrokes.length;
  return k >= r.strokeCount
    ? `the arm cannot reach the drawing where it is; ${remedy}`
    : `the arm cannot reach ${k} of the drawing's ${r.strokeCount} lines where they are; ${remedy}`;
}
