// ESLint flat config (run by `node scripts/test.mjs --only=lint` and `npx eslint .`).
// SPDX-License-Identifier: GPL-3.0-or-later
//
// The recommended JavaScript rules everywhere; React's hooks rules (the rules of hooks, the
// effect dependency lists and the React Compiler's checks) on the editor. Formatting is
// Prettier's job (.prettierrc.json), so no stylistic rule is enabled here.
import js from '@eslint/js';
import reactHooks from 'eslint-plugin-react-hooks';
import globals from 'globals';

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
    },
  },
  {
    files: ['web/**/*.{js,jsx}'],
    plugins: { 'react-hooks': reactHooks },
    rules: {
      ...reactHooks.configs['recommended-latest'].rules,
      'react-hooks/exhaustive-deps': 'error',
      // Off until web/src/app is split by concern (issue #12; another branch does it): these two
      // React Compiler checks flag the reset-on-change effects (19) and the latest-value refs
      // written in render (6) that the split replaces; everything else of the set is on.
      'react-hooks/set-state-in-effect': 'off',
      'react-hooks/refs': 'off',
    },
  },
];
