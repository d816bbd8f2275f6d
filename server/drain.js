// After an upload is refused part-way, the rest of the request body is read and thrown away so
// the client gets the answer instead of a reset connection; past `capBytes` the socket is closed.
export function drainRequest(raw, capBytes) {
  if (raw.complete || raw.destroyed) return;
  raw.unpipe();
  let seen = 0;
  raw.on('data', (chunk) => {
    seen += chunk.length;
    if (seen > capBytes) raw.socket?.destroy();
  });
  raw.on('error', () => {});
  raw.resume();
}
