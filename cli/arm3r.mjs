#!/usr/bin/env node
// The `arm3r` command (package.json "bin"): `npx arm3r --help` in the repository.
// The command line is TypeScript beside the page's src/; tsx (a dependency) compiles it as it is
// loaded, so it runs on a fresh clone right after `npm ci`, with no build step to forget.
import { register } from 'tsx/esm/api';

register();
const { main } = await import('./main.ts');
const { nodeIo } = await import('./io.ts');
process.exitCode = await main(process.argv.slice(2), nodeIo());
