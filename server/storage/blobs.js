// Durable files: bytes go to a temp file in the same folder, are fsynced, then renamed into
// place (and the folder fsynced), so a file under its final name is always complete.
// Temp files start with TEMP_PREFIX; whatever a crash leaves behind is removed at startup.
// Writes go through the promises-fs the writer is made with (node:fs/promises; tests pass one
// that fails with ENOSPC to see what a full disk does).
import fs from 'node:fs';
import nodeFsp from 'node:fs/promises';
import path from 'node:path';
import { randomBytes } from 'node:crypto';

export const TEMP_PREFIX = '.tmp-';

export function tempPathIn(dir) {
  return path.join(dir, `${TEMP_PREFIX}${process.pid}-${randomBytes(8).toString('hex')}`);
}

/** fsync a directory so a rename in it survives a power cut. */
async function syncDir(fsp, dir) {
  let fh;
  try {
    fh = await fsp.open(dir, 'r');
    await fh.sync();
  } catch (err) {
    // Some filesystems refuse fsync on a directory; the rename itself is still atomic.
    if (err.code !== 'EISDIR' && err.code !== 'EINVAL' && err.code !== 'EPERM') throw err;
  } finally {
    await fh?.close();
  }
}

/**
 * A temp file being written. `write(chunk)` appends, `commit(finalPath)` makes it durable and
 * renames it, `discard()` removes it. Exactly one of commit/discard should end its life.
 */
async function openTempFile(fsp, dir) {
  const tmp = tempPathIn(dir);
  const fh = await fsp.open(tmp, 'wx', 0o644);
  let closed = false;
  const close = async () => {
    if (!closed) {
      closed = true;
      await fh.close();
    }
  };
  return {
    path: tmp,
    async write(chunk) {
      let off = 0;
      while (off < chunk.length) {
        const { bytesWritten } = await fh.write(chunk, off, chunk.length - off);
        off += bytesWritten;
      }
    },
    /** fsync + close; call before commit (may be done ahead of the lock). */
    async flush() {
      if (!closed) {
        await fh.sync();
        await close();
      }
    },
    async commit(finalPath) {
      await this.flush();
      await fsp.rename(tmp, finalPath);
      await syncDir(fsp, path.dirname(finalPath));
    },
    async discard() {
      await close().catch(() => {});
      await fsp.rm(tmp, { force: true });
    },
  };
}

/** Writes a whole buffer durably to finalPath. */
async function writeFileDurable(fsp, finalPath, bytes) {
  const t = await openTempFile(fsp, path.dirname(finalPath));
  try {
    await t.write(bytes);
    await t.commit(finalPath);
  } catch (err) {
    await t.discard();
    throw err;
  }
}

/** The durable-write operations over one promises-fs: { openTempFile, writeFileDurable, remove }. */
export function blobWriter(fsp = nodeFsp) {
  return {
    openTempFile: (dir) => openTempFile(fsp, dir),
    writeFileDurable: (finalPath, bytes) => writeFileDurable(fsp, finalPath, bytes),
    remove: (file) => fsp.rm(file, { force: true }),
  };
}

/**
 * Startup cleanup of one folder: removes temp files and any file whose name `keep` rejects
 * (bytes that were made durable but whose metadata row never got written). Returns the
 * names removed.
 */
export function sweepFolder(dir, keep) {
  const removed = [];
  for (const name of fs.readdirSync(dir)) {
    if (name.startsWith(TEMP_PREFIX) || !keep(name)) {
      fs.rmSync(path.join(dir, name), { force: true, recursive: true });
      removed.push(name);
    }
  }
  return removed;
}

/** Serializes async work per key (e.g. per sha256, so a delete never races an upload). */
export function keyedLock() {
  const tails = new Map();
  return async function withLock(key, fn) {
    const prev = tails.get(key) || Promise.resolve();
    let release;
    const mine = new Promise((r) => (release = r));
    const tail = prev.then(() => mine);
    tails.set(key, tail);
    await prev;
    try {
      return await fn();
    } finally {
      release();
      if (tails.get(key) === tail) tails.delete(key);
    }
  };
}
