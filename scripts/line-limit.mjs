// The line limit for the source that ESLint's max-len does not read (eslint.config.js holds the
// JavaScript to it): C++, shell, Python, CSS, HTML, CMake, Rust, TypeScript declarations and the
// deployment files. The limit is Prettier's printWidth (.prettierrc.json), declared there once;
// clang-format wraps the C++ at 119 (wasm/.clang-format) but never a string it cannot break.
// Prose and data (Markdown, JSON, fixtures) are left alone. Run by the format suite
// (scripts/test.mjs); alone: node scripts/line-limit.mjs. SPDX-License-Identifier: GPL-3.0-or-later
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
export const LINE_LIMIT = JSON.parse(fs.readFileSync(path.join(root, '.prettierrc.json'), 'utf8')).printWidth;

const CHECKED = /\.(cpp|h|sh|py|css|html|cmake|rs|ts|toml|ya?ml|conf)$|^(CMakeLists\.txt|Dockerfile)$/;
// generated or not ours: the build's outputs, the web app's generated files, test fixtures
const SKIPPED = new Set(['node_modules', 'build', 'target', 'fixtures', 'public/wasm', 'public/demo']);

/** The files held to the limit, relative to the repository root, sorted. */
export function checkedFiles() {
  const files = [];
  const walk = (dir) => {
    for (const e of fs.readdirSync(path.join(root, dir), { withFileTypes: true })) {
      const rel = dir ? `${dir}/${e.name}` : e.name;
      if (e.name.startsWith('.') || SKIPPED.has(e.name) || SKIPPED.has(rel)) continue;
      if (e.isDirectory()) walk(rel);
      else if (e.isFile() && CHECKED.test(e.name)) files.push(rel);
    }
  };
  walk('');
  return files.sort();
}

/** The lines of a file over the limit: [{ line (1-based), length }]. */
export function longLines(file) {
  const lines = fs.readFileSync(path.join(root, file), 'utf8').split('\n');
  return lines.flatMap((text, i) => (text.length > LINE_LIMIT ? [{ line: i + 1, length: text.length }] : []));
}

if (process.argv[1] === fileURLToPath(import.meta.url)) {
  let over = 0;
  for (const file of checkedFiles()) {
    for (const { line, length } of longLines(file)) {
      console.log(`${file}:${line}: ${length} characters (limit ${LINE_LIMIT})`);
      over += 1;
    }
  }
  process.exit(over ? 1 : 0);
}
