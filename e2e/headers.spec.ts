/**
 * The preview server sends the security headers a host should send (tools/security-headers.ts,
 * docs/hosting.md) with the page and its files, and the page runs under them: no CSP or
 * Permissions-Policy complaint, its module workers start (the Virtual Arduino connects).
 */
import { expect, test } from '@playwright/test';
import { SECURITY_HEADERS } from '../tools/security-headers';
import { openApp } from './fixtures/app';

test('the page and its files come with the security headers, and the page runs under them', async ({
  page,
  request,
}) => {
  const { problems } = await openApp(page);
  const asset = await page.evaluate(
    () => (document.querySelector('script[type="module"][src]') as HTMLScriptElement).src,
  );
  for (const url of ['/', asset]) {
    const r = await request.get(url);
    expect(r.ok()).toBe(true);
    for (const [name, value] of Object.entries(SECURITY_HEADERS))
      expect(r.headers()[name.toLowerCase()], `${name} of ${url}`).toBe(value);
  }
  // A module worker under worker-src, and the firmware image fetched under connect-src.
  const s = await page.evaluate(() => window.arm3r.connect('virtual-arduino'));
  expect(s.connection).toMatchObject({ kind: 'virtual-arduino', state: 'idle' });
  expect(problems()).toEqual([]);
});
