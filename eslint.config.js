// ESLint flat config (run by `node scripts/test.mjs --only=lint` and `npx eslint .`).
// SPDX-License-Identifier: GPL-3.0-or-later
//
// The recommended JavaScript rules everywhere; React's hooks rules (the rules of hooks, the
// effect dependency lists and the React Compiler's checks) on the editor. Formatting is
// Prettier's job (.prettierrc.json), so the one stylistic rule is max-len, at Prettier's printWidth:
// Prettier wraps code but never a comment, a string or a template literal.
import fs from 'node:fs';
import js from '@eslint/js';
import reactHooks from 'eslint-plugin-react-hooks';
import globals from 'globals';

const { printWidth } = JSON.parse(fs.readFileSync(new URL('./.prettierrc.json', import.meta.url), 'utf8'));

export default [
  {
    ignores: ['build/**', 'public/**', 'node_modules/**', 'wasm/**', 'deploy/**', 't.mjs', '**/*.min.js'],
  },
  js.configs.recommended,
  {
    files: ['**/*.{js,jsx,mjs,cjs}'],
    languageOptions: {
      ecmaVersion: 'latest',
      sourceType: 'module',
      parserOptions: { ecmaFeatures: { jsx: true } },
      // core/ runs in Node (CLI, server) and in the browser (editor, workers) alike.
      globals: { ...globals.node, ...globals.browser, ...globals.worker },
    },
    linterOptions: { reportUnusedDisableDirectives: 'error' },
    rules: {
      'no-unused-vars': ['error', { argsIgnorePattern: '^_', caughtErrors: 'none', ignoreRestSiblings: true }],
      'max-len': ['error', { code: printWidth, tabWidth: 2 }],
    },
  },
  {
    files: ['web/**/*.{js,jsx}'],
    plugins: { 'react-hooks': reactHooks },
    rules: {
      ...reactHooks.configs['recommended-latest'].rules,
      'react-hooks/exhaustive-deps': 'error',
      // state reset on a new key: useKeyedState (web/src/app/useKeyed.js) while rendering; values
      // the callbacks read: refs written in layout effects, or effect events
      'react-hooks/set-state-in-effect': 'error',
      'react-hooks/refs': 'error',
    },
  },
];
