/**
 * The HTTP headers a host should send with Arm3R (docs/hosting.md says why each): `vite preview`
 * sends them (vite.config.ts), and web/security-headers.test.ts and e2e/headers.spec.ts check that
 * it does and that web/index.html's meta CSP says the same.
 *
 * The page is static and same-origin only: its scripts, styles, module workers (the planner, the
 * Virtual Arduino), the shipped firmware image (fetch) and the font data all come from its own
 * origin; it runs no inline script and no WebAssembly, embeds nothing and is embedded nowhere;
 * images are drawn from data: and blob: URLs (exports). It uses Web Serial (the USB cable) and,
 * for a share link, the clipboard, both only on its own origin.
 */

/**
 * The Content-Security-Policy of web/index.html's meta tag. A meta CSP cannot say
 * `frame-ancestors` (browsers ignore it there), so the header adds it.
 */
export const META_CSP =
  "default-src 'self'; script-src 'self'; style-src 'self'; img-src 'self' data: blob:; connect-src 'self'; worker-src 'self' blob:; object-src 'none'; base-uri 'none'; form-action 'none'";

export const SECURITY_HEADERS: Readonly<Record<string, string>> = Object.freeze({
  // The meta policy, and no page may frame this one (clickjacking a page that drives an arm).
  'Content-Security-Policy': `${META_CSP}; frame-ancestors 'none'`,
  // The same for browsers that do not know frame-ancestors.
  'X-Frame-Options': 'DENY',
  // A script is run only when served as one.
  'X-Content-Type-Options': 'nosniff',
  // A share link carries the program in its URL: it is sent to no one.
  'Referrer-Policy': 'no-referrer',
  // Web Serial for this origin only (and no frame's); nothing else the page does not use.
  'Permissions-Policy': 'serial=(self), usb=(), hid=(), camera=(), microphone=(), geolocation=()',
  // Another site's window that opens this page gets no handle on it, nor it on that one.
  'Cross-Origin-Opener-Policy': 'same-origin',
  // Other sites may not load this page's files into theirs.
  'Cross-Origin-Resource-Policy': 'same-origin',
});
