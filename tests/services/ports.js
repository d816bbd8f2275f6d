// Free TCP ports on 127.0.0.1 (the tests' servers listen there only).
import net from 'node:net';

export function isFree(port) {
  return new Promise((resolve) => {
    const srv = net.createServer();
    srv.once('error', () => resolve(false));
    srv.listen({ port, host: '127.0.0.1', exclusive: true }, () => srv.close(() => resolve(true)));
  });
}

export async function freePort() {
  const srv = net.createServer();
  await new Promise((r) => srv.listen({ port: 0, host: '127.0.0.1' }, r));
  const { port } = srv.address();
  await new Promise((r) => srv.close(r));
  return port;
}

/** A port p in [lo, hi) with p and p + 10000 free (SeaweedFS puts each service's gRPC at +10000). */
export async function freePortPair(lo = 20000, hi = 45000) {
  for (let i = 0; i < 200; i++) {
    const p = lo + Math.floor(Math.random() * (hi - lo));
    if ((await isFree(p)) && (await isFree(p + 10000))) return p;
  }
  throw new Error('no free port pair found');
}
