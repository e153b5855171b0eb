/** The `arm3r` bin of package.json, as a user runs it: `npx arm3r --help` in the repository. */
import { spawnSync } from 'node:child_process';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';

const ROOT = fileURLToPath(new URL('..', import.meta.url));

describe('npx arm3r', () => {
  it('runs the command line from the repository (tsx compiles it as it loads)', () => {
    const r = spawnSync('npx', ['--no-install', 'arm3r', '--help'], {
      cwd: ROOT,
      encoding: 'utf8',
      timeout: 120_000,
    });
    expect(r.stderr).toBe('');
    expect(r.status).toBe(0);
    expect(r.stdout).toMatch(/^Usage: arm3r \[options\] \[command\]/);
    expect(r.stdout).toMatch(/^ {2}run \[options\] <program> /m);
  });
});
