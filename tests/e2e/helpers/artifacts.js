// Test artefacts (screenshots) go to tests/artifacts/, which is not committed.
import { mkdirSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { REPO_ROOT } from './server.js';

export const ARTIFACTS_DIR = path.join(REPO_ROOT, 'tests/artifacts');

export function saveArtifact(name, data) {
  mkdirSync(ARTIFACTS_DIR, { recursive: true });
  const file = path.join(ARTIFACTS_DIR, name);
  writeFileSync(file, data);
  return file;
}
