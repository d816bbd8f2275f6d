// The data folder: DATA_DIR/duet.sqlite (metadata), DATA_DIR/clips/<sha256> (clip bytes,
// content-addressed), DATA_DIR/shares/<id>.f32 (solved results, little-endian Float32).
// Opening the store recovers from a crash: temp files and unreferenced files are removed.
import fs from 'node:fs';
import path from 'node:path';
import { openDatabase, makeQueries } from './db.js';
import { sweepFolder, keyedLock, blobWriter } from './blobs.js';

/** `fsp`: the promises-fs every write and delete of bytes goes through (tests inject faults). */
export function openStore(dataDir, log = console, { fsp } = {}) {
  const clipsDir = path.join(dataDir, 'clips');
  const sharesDir = path.join(dataDir, 'shares');
  fs.mkdirSync(clipsDir, { recursive: true });
  fs.mkdirSync(sharesDir, { recursive: true });

  const db = openDatabase(path.join(dataDir, 'duet.sqlite'));
  const q = makeQueries(db);

  // Recovery: nothing is being written yet, so every temp file is a leftover, and a clip file
  // no row names is one whose upload died between rename and insert.
  const shas = q.allClipShas();
  const shareFiles = q.allShareFiles();
  const removed = [
    ...sweepFolder(clipsDir, (name) => shas.has(name)),
    ...sweepFolder(sharesDir, (name) => shareFiles.has(name)),
  ];
  if (removed.length) log.info?.({ removed }, `startup cleanup removed ${removed.length} stray file(s)`);

  return {
    dataDir,
    clipsDir,
    sharesDir,
    q,
    clipPath: (sha) => path.join(clipsDir, sha),
    sharePath: (file) => path.join(sharesDir, file),
    withLock: keyedLock(),
    ...blobWriter(fsp), // openTempFile(dir), writeFileDurable(path, bytes), remove(path)
    close: () => db.close(),
  };
}
