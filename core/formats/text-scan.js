// A scanner over the bytes of a text file (BVH): whitespace-separated words with their
// 1-based line, and numbers read in place with a strict decimal syntax. Numbers never
// become strings (a 60 MB motion section would otherwise make tens of millions of them).

const POW10 = Array.from({ length: 23 }, (_, k) => 10 ** k);

const isSpace = (c) => c === 32 || c === 9 || c === 10 || c === 13 || c === 11 || c === 12;
const isDigit = (c) => c >= 48 && c <= 57;

/**
 * The value of the bytes b[s, e) as a strict decimal number: [+-] digits [. digits]
 * [e|E [+-] digits], or .digits; NaN for anything else ('0x10', 'nan', 'Infinity', '1e',
 * '1_0'). Correctly rounded: the exact fast path (at most 15 digits, |exponent| <= 22),
 * else Number() on the already validated text.
 */
export function strictDecimal(b, s, e) {
  let i = s,
    neg = false;
  if (b[i] === 43 || b[i] === 45) {
    neg = b[i] === 45;
    i++;
  }
  let mant = 0,
    sig = 0,
    exp10 = 0,
    digits = 0;
  for (; i < e && isDigit(b[i]); i++, digits++) {
    if (sig < 15) {
      mant = mant * 10 + (b[i] - 48);
      if (mant) sig++;
    } else {
      sig++;
      exp10++;
    }
  }
  if (i < e && b[i] === 46) {
    for (i++; i < e && isDigit(b[i]); i++, digits++) {
      if (sig < 15) {
        mant = mant * 10 + (b[i] - 48);
        if (mant) sig++;
        exp10--;
      } else sig++;
    }
  }
  if (digits === 0) return NaN;
  if (i < e && (b[i] === 101 || b[i] === 69)) {
    i++;
    let eneg = false,
      ev = 0,
      ed = 0;
    if (b[i] === 43 || b[i] === 45) {
      eneg = b[i] === 45;
      i++;
    }
    for (; i < e && isDigit(b[i]); i++, ed++) if (ev < 1e6) ev = ev * 10 + (b[i] - 48);
    if (ed === 0) return NaN;
    exp10 += eneg ? -ev : ev;
  }
  if (i !== e) return NaN;
  if (sig <= 15 && exp10 >= -22 && exp10 <= 22) {
    const v = exp10 < 0 ? mant / POW10[-exp10] : mant * POW10[exp10];
    return neg ? -v : v;
  }
  return Number(latin1(b, s, e));
}

function latin1(b, s, e) {
  let out = '';
  for (let i = s; i < e; i++) out += String.fromCharCode(b[i]);
  return out;
}

export class TextScanner {
  /** bytes: Uint8Array of the whole file. */
  constructor(bytes) {
    this.b = bytes;
    this.i = 0;
    this.line = 1;
    this.decoder = new TextDecoder('utf-8');
  }

  /** Skips whitespace, counting lines (LF, CRLF and a lone CR each end one). */
  skipSpace() {
    const b = this.b,
      n = b.length;
    let i = this.i;
    for (; i < n; i++) {
      const c = b[i];
      if (c === 10) this.line++;
      else if (c === 13) {
        if (b[i + 1] !== 10) this.line++;
      } else if (!isSpace(c)) break;
    }
    this.i = i;
  }

  /** Skips spaces and tabs only: the rest of the current line. */
  skipBlanks() {
    const b = this.b;
    while (this.i < b.length && (b[this.i] === 32 || b[this.i] === 9)) this.i++;
  }

  atEnd() {
    return this.i >= this.b.length;
  }

  /** At a line end (LF, CR) or the end of the file, after blanks. */
  atLineEnd() {
    this.skipBlanks();
    const c = this.b[this.i];
    return this.i >= this.b.length || c === 10 || c === 13;
  }

  /** The next word as [start, end) byte offsets (after whitespace), or null at the end. */
  wordBounds() {
    this.skipSpace();
    const b = this.b,
      s = this.i;
    let i = s;
    while (i < b.length && !isSpace(b[i])) i++;
    this.i = i;
    return i > s ? [s, i] : null;
  }

  /** The next word as { s, line } or null at the end of the file. */
  word() {
    this.skipSpace();
    const line = this.line;
    const w = this.wordBounds();
    return w ? { s: this.text(w[0], w[1]), line } : null;
  }

  text(s, e) {
    const b = this.b;
    for (let i = s; i < e; i++) if (b[i] >= 0x80) return this.decoder.decode(b.subarray(s, e));
    return latin1(b, s, e);
  }

  /** Non-blank lines from here to the end (for a frame count that does not fit). */
  countLines() {
    const b = this.b;
    let lines = 0,
      blank = true;
    for (let i = this.i; i < b.length; i++) {
      const c = b[i];
      if (c === 10 || c === 13) {
        if (!blank) lines++;
        blank = true;
      } else if (c !== 32 && c !== 9) blank = false;
    }
    return blank ? lines : lines + 1;
  }
}
