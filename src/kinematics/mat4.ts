/**
 * 4x4 homogeneous transforms.
 *
 * Layout: a {@link Mat4} is 16 numbers in COLUMN-MAJOR order, exactly like three.js
 * `Matrix4.elements`, so a view can do `new Matrix4().fromArray(m)`. The element in row r, column c
 * (both 0-based) is `m[c * 4 + r]`; the translation (p_x, p_y, p_z) is `m[12], m[13], m[14]`, and
 * the rotation's first column (the frame's x axis, n in eq 9) is `m[0], m[1], m[2]`.
 */

/** 16 numbers, column-major (three.js `Matrix4.elements` order): `m[col * 4 + row]`. */
export type Mat4 = Float64Array | number[];

/** The 4x4 identity. */
export function identity(): Float64Array {
  const m = new Float64Array(16);
  m[0] = m[5] = m[10] = m[15] = 1;
  return m;
}

/** Element at (row, col), 0-based, of a column-major {@link Mat4}. */
export function at(m: Mat4, row: number, col: number): number {
  return m[col * 4 + row]!;
}

/** a * b (both column-major), written into `out` (which may not alias a or b), returned. */
export function multiply(a: Mat4, b: Mat4, out: Mat4 = new Float64Array(16)): Mat4 {
  for (let c = 0; c < 4; c++) {
    const b0 = b[c * 4]!,
      b1 = b[c * 4 + 1]!,
      b2 = b[c * 4 + 2]!,
      b3 = b[c * 4 + 3]!;
    for (let r = 0; r < 4; r++) {
      out[c * 4 + r] = a[r]! * b0 + a[4 + r]! * b1 + a[8 + r]! * b2 + a[12 + r]! * b3;
    }
  }
  return out;
}

/**
 * The Denavit-Hartenberg link transform of eqs (1)-(2):
 * `i-1 T i = Rot(z, theta) * Trans(z, d) * Trans(x, a) * Rot(x, alpha)` =
 * ```
 * | cos th   -cos al sin th    sin al sin th   a cos th |
 * | sin th    cos al cos th   -sin al cos th   a sin th |
 * |   0          sin al           cos al          d     |
 * |   0            0                0             1     |
 * ```
 * returned column-major (see {@link Mat4}). Lengths in cm, angles in radians.
 */
export function dhTransform(aCm: number, alphaRad: number, dCm: number, thetaRad: number): Float64Array {
  const ct = Math.cos(thetaRad),
    st = Math.sin(thetaRad),
    ca = Math.cos(alphaRad),
    sa = Math.sin(alphaRad);
  const m = new Float64Array(16);
  m[0] = ct;
  m[1] = st;
  m[4] = -ca * st;
  m[5] = ca * ct;
  m[6] = sa;
  m[8] = sa * st;
  m[9] = -sa * ct;
  m[10] = ca;
  m[12] = aCm * ct;
  m[13] = aCm * st;
  m[14] = dCm;
  m[15] = 1;
  return m;
}
