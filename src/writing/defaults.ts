/**
 * The Writing panel's defaults, in a module of their own (plain constants, nothing else), so the
 * page's main bundle can use them without the font data and the planner, which run in the
 * planning worker.
 */
import type { TextStyle, WritingArea } from './layout';

/**
 * The default writing area for the paper's arm (src/arm PAPER): centred at (0, 17) cm, 18 cm along
 * x by 4 cm, text horizontal, for 2 cm letters.
 *
 * Found by computation: for cap heights 1, 1.5, 2, 2.5 and 3 cm, "0123456789" was laid out centred
 * at every (x, y) on a 1 cm grid (x -20..20, y 0..24) and the pen orientation chosen by bestPhi; the
 * best centre and its smallest joint margin (distance of any joint to its nearer limit) were
 * 1 cm at (1, 18): 49.8 deg; 1.5 cm at (0, 18): 42.0 deg; 2 cm at (0, 17): 34.1 deg (phi 146.5 deg);
 * 2.5 cm at (0, 16): 25.2 deg; 3 cm at (-1, 15): 17.6 deg. 2 cm letters at (0, 17) keep every joint
 * more than 30 deg inside its limits (room to move the area a few cm or tilt it) while the digits
 * stay big enough to read across a classroom; the line is 16 cm long.
 */
export const DEFAULT_AREA: WritingArea = Object.freeze({ x: 0, y: 17, angle: 0, width: 18, height: 4 });

/** 2 cm capitals, the font's own spacing, lines 1.5 em apart. */
export const DEFAULT_STYLE: TextStyle = Object.freeze({ charHeight: 2, letterSpacing: 0, lineSpacing: 1.5 });
