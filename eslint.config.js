import js from '@eslint/js';
import tseslint from 'typescript-eslint';
import globals from 'globals';

// What the shipped tree (src/ and web/ outside their *.test.ts) must not import.
const noTestRunners = [
  { name: 'vitest', message: 'Test code lives in *.test.ts or test-support/, not in the shipped tree.' },
  { name: '@playwright/test', message: 'Test code lives in e2e/, not in the shipped tree.' },
];
const noNode = {
  group: ['node:*'],
  message: 'The shipped tree runs in a browser: Node-only code goes in tools/.',
};
const noTestSupport = {
  group: ['**/test-support/**', '**/tools/**'],
  message:
    'test-support/ and tools/ are for tests, benchmarks and scripts; the page reaches them only from web/test-hooks/ (e2e build).',
};
// Vite injects CSS imported from a module as an inline <style> in dev, which the page's CSP
// (style-src 'self') blocks: stylesheets are @imported from web/style.css instead.
const noCssImport = {
  group: ['*.css'],
  message: "@import it from web/style.css: the CSP blocks Vite's inline <style> in dev.",
};
const restrict = (...patterns) => ['error', { paths: noTestRunners, patterns }];

// The protocol is the only door to the board: a command line is built by src/protocol's builders
// (commands.ts), never written as a string (docs/new-protocol-command.md). A string or template
// literal that starts like a `$` command (`'$E 0'`, `\`$C ${j} ...\``, `'\n$I\n'`) is refused
// outside src/protocol; tests, test doubles and docs examples speak the wire and are not linted
// by this rule.
const COMMAND_LITERAL = '/^\\s*\\$[A-Za-z]/';
const commandMessage =
  'Build protocol commands with src/protocol (commands.ts) and send them through a typed Connection method, not as a string literal (docs/new-protocol-command.md).';
const noCommandLiterals = [
  'error',
  { selector: `Literal[value=${COMMAND_LITERAL}]`, message: commandMessage },
  { selector: `TemplateLiteral[quasis.0.value.raw=${COMMAND_LITERAL}]`, message: commandMessage },
];

export default tseslint.config(
  {
    ignores: [
      'dist/',
      'node_modules/',
      'test-results/',
      'playwright-report/',
      'firmware/build/',
      'web/public/',
      'dist-e2e/',
    ],
  },
  js.configs.recommended,
  ...tseslint.configs.strict,
  {
    languageOptions: { globals: { ...globals.browser, ...globals.node } },
    rules: {
      '@typescript-eslint/no-unused-vars': ['error', { argsIgnorePattern: '^_', varsIgnorePattern: '^_' }],
      '@typescript-eslint/no-non-null-assertion': 'off',
    },
  },
  {
    // The page runs in a browser: no test runner, no Node built-ins, nothing from test-support/
    // or tools/ (the e2e build's hooks in web/test-hooks/ aside: main.ts leaves them out of the
    // production build).
    files: ['web/**/*.ts'],
    ignores: ['web/**/*.test.ts', 'web/test-hooks/**'],
    rules: { 'no-restricted-imports': restrict(noNode, noTestSupport, noCssImport) },
  },
  {
    files: ['web/test-hooks/**/*.ts'],
    ignores: ['web/test-hooks/**/*.test.ts'],
    rules: { 'no-restricted-imports': restrict(noNode, noCssImport) },
  },
  {
    // src/ is pure logic: it must not touch the DOM.
    files: ['src/**/*.ts'],
    ignores: ['src/**/*.test.ts'],
    languageOptions: { globals: { ...globals.es2022 } },
    rules: {
      'no-restricted-globals': ['error', 'document', 'window', 'localStorage', 'navigator'],
      'no-restricted-imports': restrict(noNode, noTestSupport),
    },
  },
  {
    files: ['src/**/*.ts', 'web/**/*.ts', 'cli/**/*.ts'],
    ignores: ['src/protocol/**', '**/*.test.ts', 'web/test-hooks/**'],
    rules: { 'no-restricted-syntax': noCommandLiterals },
  },
  {
    // cli/ is the product's command line (Node): no test runner, nothing from test-support/ or tools/.
    files: ['cli/**/*.ts'],
    ignores: ['cli/**/*.test.ts'],
    rules: { 'no-restricted-imports': restrict(noTestSupport) },
  },
);
