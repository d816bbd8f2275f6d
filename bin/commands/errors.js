// The CLI's error kinds and exit codes: 2 for a command line that cannot be run as given
// (unknown option, missing or bad value), 1 for everything else (a bad input file, an output
// that cannot be written, a solve that failed). bin/duet.js prints one line and exits.

/** A problem with the command line itself. */
export class UsageError extends Error {
  constructor(message) {
    super(message);
    this.name = 'UsageError';
  }
}

/** A problem with one named file (an input that cannot be read, an output that cannot be written). */
export class FileError extends Error {
  constructor(file, reason, { line = 0 } = {}) {
    super(`${file}${line ? `:${line}` : ''}: ${reason}`);
    this.name = 'FileError';
    this.file = file;
    this.line = line;
    this.reason = reason;
  }
}

/**
 * Exit code for an error. Besides UsageError, a plain Error whose message starts with or
 * names an option ('--out DIR is required', 'give --keyframes or --max-gap, not both') is
 * a command's own argument check (the commands throw those as plain Errors).
 */
export function exitCodeOf(e) {
  if (e instanceof UsageError) return 2;
  if (e?.constructor === Error && /(^|\s)--[a-z]/.test(e.message)) return 2;
  return 1;
}
