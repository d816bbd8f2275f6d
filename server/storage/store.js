// The embedded store (the default): DATA_DIR/duet.sqlite (metadata), DATA_DIR/clips/<sha256>
// (clip bytes, content-addressed), DATA_DIR/shares/<id>.f32 (solved results, little-endian
// Float32). Opening it recovers from a crash: temp files and unreferenced files are removed.
//
// The interface every store offers the routes (pg-s3.js offers the same over PostgreSQL and
// an S3 bucket):
//   q                    metadata queries (db.js names them; values here, promises there: await them)
//   withLock(key, fn)    runs fn while no other holder of key runs (per sha256: delete vs upload)
//   clips / shares       blob buckets, keyed by sha256 / result file name:
//     stage()              -> { write(chunk), flush(), commit(key), discard() } for a streamed upload
//     put(key, bytes)      durable write of a whole buffer
//     has(key), read(key) -> Buffer, stream(key) -> Readable, remove(key), list() -> names (temp ones too)
//   close()
import fs from 'node:fs';
import path from 'node:path';
import { openDatabase, makeQueries } from './db.js';
import { sweepFolder, keyedLock, blobWriter } from './blobs.js';

/** A folder of durable files as a blob bucket (see the interface above). */
function folderBucket(dir, writer) {
  const at = (key) => path.join(dir, key);
  return {
    stage: async () => {
      const t = await writer.openTempFile(dir);
      return { ...t, commit: (key) => t.commit(at(key)) };
    },
    put: (key, bytes) => writer.writeFileDurable(at(key), bytes),
    has: async (key) => fs.existsSync(at(key)),
    read: (key) => fs.promises.readFile(at(key)),
    stream: async (key) => fs.createReadStream(at(key)),
    remove: (key) => writer.remove(at(key)),
    list: async () => fs.readdirSync(dir).sort(),
  };
}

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

  const writer = blobWriter(fsp);
  return {
    kind: 'embedded',
    dataDir,
    clipsDir,
    sharesDir,
    q,
    clips: folderBucket(clipsDir, writer),
    shares: folderBucket(sharesDir, writer),
    withLock: keyedLock(),
    close: async () => db.close(),
  };
}
