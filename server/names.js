// Names that come from uploads (file names, character names in the files): kept as given,
// within a length, and neutralised wherever the server shows them (API answers, the download
// file name), so a name cannot reorder the text around it or split a character.

export const MAX_NAME_LENGTH = 255; // UTF-16 code units

// Bidirectional embeddings, overrides and isolates: U+202A-U+202E, U+2066-U+2069.
const BIDI_CONTROLS = /[\u202a-\u202e\u2066-\u2069]/g;
const LONE_SURROGATE = /[\ud800-\udbff](?![\udc00-\udfff])|(?<![\ud800-\udbff])[\udc00-\udfff]/g;

/** At most `max` code units, never ending or starting inside a surrogate pair. */
export function truncateName(s, max = MAX_NAME_LENGTH, { keepEnd = false } = {}) {
  if (s.length <= max) return s;
  if (keepEnd) {
    let start = s.length - max;
    if (/[\udc00-\udfff]/.test(s[start]) && /[\ud800-\udbff]/.test(s[start - 1])) start++;
    return s.slice(start);
  }
  let end = max;
  if (/[\ud800-\udbff]/.test(s[end - 1]) && /[\udc00-\udfff]/.test(s[end])) end--;
  return s.slice(0, end);
}

/** A name as stored: control characters removed (they are never part of a name), bounded. */
export function storedName(s, opts) {
  const kept = [...String(s ?? '')].filter((ch) => ch > '\u001f' && ch !== '\u007f').join('');
  return truncateName(kept, MAX_NAME_LENGTH, opts);
}

/** A name as shown: bidi controls removed, broken surrogates replaced by U+FFFD. */
export function shownName(s) {
  return String(s ?? '')
    .replace(BIDI_CONTROLS, '')
    .replace(LONE_SURROGATE, '\ufffd');
}
