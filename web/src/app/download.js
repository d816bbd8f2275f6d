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
  return String(name || 'character').replace(/[^\w.-]+/g, '_').replace(/^_+|_+$/g, '') || 'character';
}
