// Reading a clip named on the command line: every failure names the file (a folder, a
// missing or unreadable file, a format error, a reader's own RangeError).
import fs from 'node:fs';
import path from 'node:path';
import { readClipFile } from '../../core/formats/read-clip.js';
import { FormatError, UnsupportedFormatError } from '../../core/formats/errors.js';
import { FileError } from './errors.js';

const REASONS = { ENOENT: 'no such file', EACCES: 'permission denied', EISDIR: 'is a folder, not a clip file' };

/** readClipArg(file, options) -> Scene, as core/formats/read-clip.js reads it. */
export async function readClipArg(file, options = {}) {
  let bytes;
  try {
    if (fs.statSync(file).isDirectory()) throw Object.assign(new Error('folder'), { code: 'EISDIR' });
    bytes = fs.readFileSync(file);
  } catch (e) {
    throw new FileError(file, `cannot read: ${REASONS[e.code] ?? e.message}`);
  }
  try {
    return await readClipFile(bytes, path.basename(file), options);
  } catch (e) {
    // the reader names the file by its base name; the path as given is clearer here
    if (e instanceof FormatError) throw new FileError(file, e.reason, { line: e.line });
    if (e instanceof UnsupportedFormatError) throw new FileError(file, 'unsupported file type (expected .bvh or .fbx)');
    throw new FileError(file, `cannot read: ${e?.message ?? e}`);
  }
}
