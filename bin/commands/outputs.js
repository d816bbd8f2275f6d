// The files a command writes, checked before any work and written all or nothing: each is
// staged under a temporary name beside its final one and renamed only when every output
// was made and validated (no NaN, no Infinity), so a failure never leaves half a set
// behind. Temporary files of a run that did not commit are removed when the process ends.
import fs from 'node:fs';
import path from 'node:path';
import { FileError } from './errors.js';

/** Throws FileError unless dir is a folder or could be made as one (its nearest existing
 *  ancestor is a writable folder and nothing on the way is a file). */
export function checkFolder(dir) {
  let p = path.resolve(dir);
  for (;;) {
    let st = null;
    try {
      st = fs.statSync(p);
    } catch (e) {
      const absent = e.code === 'ENOENT' || e.code === 'ENOTDIR';
      if (!absent) throw new FileError(dir, `cannot use as output folder: ${e.message}`);
    }
    if (st) {
      if (!st.isDirectory()) {
        const self = p === path.resolve(dir);
        throw new FileError(dir, self ? 'is a file, not a folder' : `cannot be made: ${p} is a file`);
      }
      try {
        fs.accessSync(p, fs.constants.W_OK | fs.constants.X_OK);
      } catch {
        throw new FileError(dir, `cannot write in ${p}`);
      }
      return;
    }
    const up = path.dirname(p);
    if (up === p) throw new FileError(dir, 'no existing folder above it');
    p = up;
  }
}

/** The path of the first number in value that is not finite ('metrics.boneErrorPct'), or null. */
export function firstNonFinite(value, at = '') {
  if (typeof value === 'number') return Number.isFinite(value) ? null : at || '(value)';
  if (value && typeof value === 'object') {
    if (ArrayBuffer.isView(value)) {
      for (let k = 0; k < value.length; k++) if (!Number.isFinite(value[k])) return `${at}[${k}]`;
      return null;
    }
    for (const [k, v] of Object.entries(value)) {
      const bad = firstNonFinite(v, Array.isArray(value) ? `${at}[${k}]` : at ? `${at}.${k}` : k);
      if (bad) return bad;
    }
  }
  return null;
}

/**
 * prepareOutputs({ folder, files }) -> { stage(file, text | bytes), stageJSON(file, value), commit(), discard() }.
 * folder: where staged files go unless named elsewhere; files: other paths (a report) to
 * check now. Call before the solve: a bad folder fails in a second, not after minutes.
 */
export function prepareOutputs({ folder, files = [] }) {
  checkFolder(folder);
  for (const f of files) {
    if (fs.existsSync(f) && fs.statSync(f).isDirectory()) throw new FileError(f, 'is a folder, not a file');
    checkFolder(path.dirname(path.resolve(f)));
  }
  const staged = []; // [temporary, final]
  let done = false;
  const discard = () => {
    if (!done) for (const [tmp] of staged) fs.rmSync(tmp, { force: true });
  };
  process.once('exit', discard);
  const stage = (file, text) => {
    // text outputs (BVH) are checked here; binary ones (a GLB) are their maker's to check
    if (typeof text === 'string' && /\bNaN\b|\bInfinity\b/.test(text)) {
      throw new FileError(file, 'not written: the result holds NaN or Infinity');
    }
    fs.mkdirSync(path.dirname(path.resolve(file)), { recursive: true });
    const tmp = `${file}.${process.pid}.partial`;
    staged.push([tmp, file]);
    try {
      fs.writeFileSync(tmp, text);
    } catch (e) {
      throw new FileError(file, `cannot write: ${e.message}`);
    }
    return file;
  };
  return {
    stage,
    stageJSON(file, value) {
      const bad = firstNonFinite(value);
      if (bad) throw new FileError(file, `not written: ${bad} is not a finite number`);
      return stage(file, JSON.stringify(value, null, 2));
    },
    commit() {
      for (const [tmp, file] of staged) {
        try {
          fs.renameSync(tmp, file);
        } catch (e) {
          throw new FileError(file, `cannot write: ${e.message}`);
        }
      }
      done = true;
      process.removeListener('exit', discard);
    },
    discard,
  };
}
