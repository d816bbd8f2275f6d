// Shares: a retargeted result under an unguessable id. A share names its clips (it does not
// copy them); the solved result is kept as binary (little-endian Float32) in a file.
// Only a clip's owner may name it: the request presents each clip's owner token.
//   POST   /api/shares              JSON { scene: { clips: [id...], ... }, clipTokens, settings, edits, result }
//   GET    /api/shares/:id          the same JSON back (+ id, url, createdAt, removedClips)
//   GET    /api/shares/:id/result   the result bytes alone (application/octet-stream)
//   DELETE /api/shares/:id          the share's owner token in `Authorization: Bearer <t>` or `x-share-token`
import { ApiError, notFound } from '../errors.js';
import { randomId, looksLikeId, newToken, sha256Hex, tokenMatches, tokenFrom } from '../ids.js';
import { shownName } from '../names.js';
import { shareBodySchema, shareSchemaError, checkJsonLimits, SHARE_LIMITS } from '../share-schema.js';

const BASE64 = /^[A-Za-z0-9+/]*={0,2}$/;

/** f(v) now for a value, after it for a promise. */
const andThen = (v, f) => (typeof v?.then === 'function' ? v.then(f) : f(v));

const isPlainObject = (v) => v !== null && typeof v === 'object' && !Array.isArray(v);
const bad = (detail) => new ApiError(400, 'invalid_share', detail);

/** A POSTed share (its shape already checked by shareBodySchema) -> { doc, clipIds, clipTokens, bytes|null }. */
export function parseShare(body) {
  const { scene, settings = {}, edits = [], result = null, clipTokens = {} } = body;
  const clips = scene.clips;
  let bytes = null;
  let resultMeta = null;
  if (result !== null) {
    const { data, ...meta } = result;
    if (result.encoding !== 'f32-base64') {
      throw new ApiError(
        400,
        'unsupported_encoding',
        'result.encoding must be "f32-base64" (base64 of a little-endian Float32Array), ' +
          `not ${JSON.stringify(result.encoding)}.`,
      );
    }
    if (typeof data !== 'string' || data.length % 4 !== 0 || !BASE64.test(data)) {
      throw bad('result.data must be standard base64 (padded) of a little-endian Float32Array.');
    }
    bytes = Buffer.from(data, 'base64');
    if (bytes.length % 4 !== 0)
      throw bad(`result.data decodes to ${bytes.length} bytes, not a whole number of float32s.`);
    const floats = bytes.length / 4;
    if (meta.frames > 0 && floats % meta.frames !== 0) {
      throw bad(`result.data holds ${floats} floats, which does not split into ${meta.frames} frames.`);
    }
    resultMeta = meta;
  }
  return { doc: { scene, settings, edits, result: resultMeta }, clipIds: [...new Set(clips)], clipTokens, bytes };
}

/** The names in a share's scene that the editor shows (title, files, characters, props), shown safely. */
function shownNames(scene) {
  if (!isPlainObject(scene)) return;
  if (typeof scene.title === 'string') scene.title = shownName(scene.title);
  if (Array.isArray(scene.files)) scene.files = scene.files.map((f) => (typeof f === 'string' ? shownName(f) : f));
  if (Array.isArray(scene.characters)) {
    for (const c of scene.characters) if (isPlainObject(c) && typeof c.name === 'string') c.name = shownName(c.name);
  }
  if (Array.isArray(scene.props)) {
    for (const p of scene.props) if (isPlainObject(p) && typeof p.name === 'string') p.name = shownName(p.name);
  }
}

export default function shareRoutes(app, { store, maxUploadBytes }) {
  const missingClipsError = (missing) =>
    new ApiError(404, 'clip_not_found', `The share names clip(s) that do not exist: ${missing.join(', ')}.`);

  const findShare = async (id) => {
    const row = looksLikeId(id) ? await store.q.getShare(id) : null;
    if (!row) throw notFound('share', id);
    return row;
  };

  app.post(
    '/api/shares',
    {
      // base64 is 4/3 of the bytes; allow the rest of the JSON on top.
      bodyLimit: Math.ceil((maxUploadBytes * 4) / 3) + 1024 * 1024,
      // Before the schema: the limits no schema can say, on the parsed body.
      preValidation: async (request) => {
        if (!/^application\/json\s*(;|$)/i.test(request.headers['content-type'] || '')) {
          throw new ApiError(415, 'unsupported_media_type', 'Send a share as application/json.');
        }
        if (!isPlainObject(request.body)) {
          throw bad('The body must be a JSON object { scene, clipTokens, settings, edits, result }.');
        }
        checkJsonLimits(request.body, { skip: (where) => where === 'body.result.data' });
      },
      schema: { body: shareBodySchema },
      schemaErrorFormatter: shareSchemaError,
    },
    async (request, reply) => {
      const { doc, clipIds, clipTokens, bytes } = parseShare(request.body);
      const docJson = JSON.stringify(doc);
      if (docJson.length > SHARE_LIMITS.maxDocBytes) {
        throw new ApiError(
          413,
          'share_too_large',
          `The share without its result is ${docJson.length} bytes of JSON; at most ${SHARE_LIMITS.maxDocBytes}.`,
        );
      }
      const missing = await store.q.missingClips(clipIds);
      if (missing.length) throw missingClipsError(missing);
      // Naming a clip pins it in other people's links: only its owner may do that.
      const hashes = await Promise.all(clipIds.map((c) => store.q.clipTokenHash(c)));
      const notOwned = clipIds.filter(
        (c, i) => !tokenMatches(Object.hasOwn(clipTokens, c) ? clipTokens[c] : null, hashes[i]),
      );
      if (notOwned.length) {
        throw new ApiError(
          403,
          'forbidden',
          `A share may only name clips whose owner token it presents ` +
            `(\`clipTokens: { "<clipId>": "<token>" }\`); missing or wrong for: ${notOwned.join(', ')}.`,
        );
      }

      const id = randomId(16);
      const token = newToken();
      const resultFile = bytes ? `${id}.f32` : null;
      if (bytes) await store.shares.put(resultFile, bytes);
      try {
        // Re-checked inside the transaction: a clip deleted meanwhile fails the share, not the clip.
        await store.q.insertShare(
          {
            id,
            doc: docJson,
            result_file: resultFile,
            result_bytes: bytes ? bytes.length : null,
            created_at: new Date().toISOString(),
            token_hash: sha256Hex(token),
          },
          clipIds,
          // SQLite's transaction is synchronous and gets the ids, PostgreSQL's awaits a promise.
          () =>
            andThen(store.q.missingClips(clipIds), (gone) => {
              if (gone.length) throw missingClipsError(gone);
            }),
        );
      } catch (err) {
        if (resultFile) await store.shares.remove(resultFile);
        throw err;
      }
      reply.code(201);
      return { id, url: `/s/${id}`, token };
    },
  );

  app.get('/api/shares/:id', async (request) => {
    const row = await findShare(request.params.id);
    const doc = JSON.parse(row.doc);
    if (row.result_file && doc.result) {
      const bytes = await store.shares.read(row.result_file);
      doc.result = { ...doc.result, data: bytes.toString('base64') };
    }
    shownNames(doc.scene);
    // Clips their owners deleted since: the share stays, and says which ones are gone.
    const removedClips = await store.q.missingClips([...new Set(doc.scene?.clips ?? [])]);
    return { id: row.id, url: `/s/${row.id}`, createdAt: row.created_at, ...doc, removedClips };
  });

  app.get('/api/shares/:id/result', async (request, reply) => {
    const row = await findShare(request.params.id);
    if (!row.result_file) throw new ApiError(404, 'no_result', 'This share has no solved result.');
    const body = await store.shares.stream(row.result_file);
    // The bytes never change, but the share can be deleted: caches ask again each time.
    reply
      .type('application/octet-stream')
      .header('content-length', row.result_bytes)
      .header('cache-control', 'no-cache');
    return reply.send(body);
  });

  app.delete('/api/shares/:id', async (request) => {
    const row = await findShare(request.params.id);
    const token = tokenFrom(request.headers, 'x-share-token');
    if (!token) {
      throw new ApiError(
        401,
        'token_required',
        'Deleting a share needs its owner token: `Authorization: Bearer <token>` or `x-share-token`.',
      );
    }
    if (!row.token_hash || !tokenMatches(token, row.token_hash)) {
      throw new ApiError(
        403,
        'forbidden',
        row.token_hash
          ? 'The token does not own this share.'
          : 'This share was made before shares had owner tokens and cannot be deleted through the API.',
      );
    }
    await store.q.deleteShare(row.id);
    // After the row: a crash in between leaves a file no row names, removed at the next start.
    if (row.result_file) await store.shares.remove(row.result_file);
    return { id: row.id, deleted: true };
  });
}
