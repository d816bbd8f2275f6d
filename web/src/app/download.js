// Saves bytes or text as a file download from the page.
export function download(name, data, type = 'application/octet-stream') {
  const blob = data instanceof Blob ? data : new Blob([data], { type });
  const url = URL.createObjectURL(blob);
  const a = document.createElement('a');
  a.href = url;
  a.download = name;
  a.style.display = 'none';
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 10_000);
}

/** A file-name-safe version of a character or scene name. */
export function safeName(name) {
  return (
    String(name || 'character')
      .replace(/[^\w.-]+/g, '_')
      .replace(/^_+|_+$/g, '') || 'character'
  );
}

const CLIP_EXTENSION = /\.(bvh|fbx)$/i;

/**
 * The file name of an export: "<stem>_retargeted.<ext>", so it never takes the name of the
 * clip it came from (22_17.bvh -> 22_17_retargeted.bvh). `taken` (a Set) holds names already
 * used in this export; a second character of the same name gets "_2".
 */
export function exportName(stem, ext, taken = null) {
  const base = `${safeName(String(stem ?? '').replace(CLIP_EXTENSION, ''))}_retargeted`;
  let name = `${base}.${ext}`;
  for (let n = 2; taken?.has(name); n++) name = `${base}_${n}.${ext}`;
  taken?.add(name);
  return name;
}

/** A scene's file stem from its title: "22_17.bvh + 23_17.bvh" -> "22_17-23_17"; a demo's name as it is. */
export function sceneStem(title) {
  const parts = String(title || 'duet-scene')
    .split(/\s+\+\s+/)
    .map((p) => p.trim().replace(CLIP_EXTENSION, ''));
  return parts.filter(Boolean).join('-') || 'duet-scene';
}
