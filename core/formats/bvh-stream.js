// BVH text written to a stream piece by piece (bvhChunks), waiting for the stream to drain:
// a long take's export never holds the whole file as one string. Any writable with write()
// returning false when full and a 'drain' event (Node's streams); ends the stream.
import { bvhChunks } from './bvh.js';

/** writeBVHStream(character, stream, { includeRestFrame, onFrames }) -> Promise of the bytes' end. */
export async function writeBVHStream(character, stream, options = {}) {
  const failed = new Promise((_, reject) => stream.once('error', reject));
  failed.catch(() => {});
  for (const chunk of bvhChunks(character, options)) {
    if (!stream.write(chunk)) await Promise.race([new Promise((r) => stream.once('drain', r)), failed]);
  }
  await Promise.race([new Promise((r) => stream.end(r)), failed]);
}
