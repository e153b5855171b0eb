/**
 * The page's security headers (tools/security-headers.ts, docs/hosting.md): `vite preview` sends
 * them, and web/index.html's meta CSP is the header's policy without frame-ancestors (which a
 * meta tag cannot carry), so the page runs under one policy from a host and from a file server.
 */
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import config from '../vite.config';
import { META_CSP, SECURITY_HEADERS } from '../tools/security-headers';

const html = readFileSync(new URL('./index.html', import.meta.url), 'utf8');

describe('security headers', () => {
  it('vite preview sends them', () => {
    expect(config.preview?.headers).toEqual(SECURITY_HEADERS);
  });

  it('the meta CSP in index.html is the header’s policy without frame-ancestors', () => {
    const meta = /http-equiv="Content-Security-Policy"\s+content="([^"]*)"/.exec(html);
    expect(meta?.[1]).toBe(META_CSP);
    expect(SECURITY_HEADERS['Content-Security-Policy']).toBe(`${META_CSP}; frame-ancestors 'none'`);
  });
});
