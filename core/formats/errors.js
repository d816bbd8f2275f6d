// Errors that format readers throw: they always say which file and, where there is one, which
// line, so a user (or the server's 400 answer) can point at the problem.

export class FormatError extends Error {
  constructor(message, { file = '', line = 0 } = {}) {
    const where = file ? (line ? `${file}:${line}: ` : `${file}: `) : line ? `line ${line}: ` : '';
    super(where + message);
    this.name = 'FormatError';
    this.file = file;
    this.line = line;
    this.reason = message;
  }
}

export class UnsupportedFormatError extends Error {
  constructor(fileName) {
    super(`${fileName}: unsupported file type (expected .bvh or .fbx)`);
    this.name = 'UnsupportedFormatError';
    this.file = fileName;
  }
}

/**
 * A motion that stops early (a cut-off download or copy): the frames before the cut are whole.
 * intactFrames: how many frame lines are complete; frames: what the header says. Reading the
 * file again with { intactFrames } (parseBVH) opens those.
 */
export class TruncatedMotionError extends FormatError {
  constructor(message, { file = '', line = 0, intactFrames = 0, frames = 0 } = {}) {
    super(message, { file, line });
    // name stays 'FormatError': callers across processes (the server's readers) know it by name
    this.truncated = true;
    this.intactFrames = intactFrames;
    this.frames = frames;
  }
}
