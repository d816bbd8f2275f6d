// Clips: upload (validated with the project's reader), metadata, bytes, delete by the owner.
//   POST   /api/clips            multipart, one or more .bvh/.fbx files (any field name); with a
//                                 field kind=rig before the files: characters (.glb/.gltf/.fbx/.bvh)
//                                 checked with core/rig/read-rig.js (issue #11: shares carry them)
//   GET    /api/clips/:id        metadata
//   GET    /api/clips/:id/file   the exact uploaded bytes
//   DELETE /api/clips/:id        owner token in `Authorization: Bearer <t>` or `x-clip-token`
import { createHash } from 'node:crypto';
import { ApiError, notFound, uploadTooLargeText } from '../errors.js';
import { randomId, newToken, sha256Hex, tokenMatches, looksLikeId, tokenFrom } from '../ids.js';
import { formatOfName, contentTypeOf, cleanClipName, CLIP_FORMATS, RIG_FORMATS } from '../formats.js';
import { readUpload } from '../clip-reader.js';
import { shownName, MAX_NAME_LENGTH } from '../names.js';
import { drainRequest } from '../drain.js';

const MAX_FILES_PER_UPLOAD = 32;

// What the API says about a clip, as response schemas: Fastify serializes by them, so only these
// fields, with these types, ever leave the server (never token_hash, say).
const CLIP_FIELDS = {
  id: { type: 'string' },
  name: { type: 'string', maxLength: MAX_NAME_LENGTH },
  format: { type: 'string', enum: Object.keys(CLIP_FORMATS) },
  characters: { type: 'array', items: { type: 'string', maxLength: MAX_NAME_LENGTH } },
  joints: { type: 'integer', minimum: 0 },
  frames: { type: 'integer', minimum: 0 },
  fps: { type: 'number', minimum: 0 },
  size: { type: 'integer', minimum: 0 },
  sha256: { type: 'string' },
};
const clipSchema = {
  type: 'object',
  additionalProperties: false,
  properties: { ...CLIP_FIELDS, uploadedAt: { type: 'string' } },
};
const uploadedSchema = {
  type: 'object',
  properties: {
    clips: {
      type: 'array',
      items: { type: 'object', additionalProperties: false, properties: { ...CLIP_FIELDS, token: { type: 'string' } } },
    },
  },
};

export function clipJson(row) {
  return {
    id: row.id,
    name: shownName(row.name),
    format: row.format,
    characters: row.characters.map(shownName),
    joints: row.joints,
    frames: row.frames,
    fps: row.fps,
    size: row.size,
    sha256: row.sha256,
    uploadedAt: row.uploaded_at,
  };
}

export default function clipRoutes(app, { store, summarize, maxUploadBytes, maxUploadMb, maxUploadsPerClient }) {
  const tooLarge = () => new ApiError(413, 'payload_too_large', uploadTooLargeText(maxUploadMb));
  const accepted = Object.keys(CLIP_FORMATS)
    .map((e) => '.' + e)
    .join(', ');
  const acceptedRigs = Object.keys(RIG_FORMATS)
    .map((e) => '.' + e)
    .join(', ');

  const findClip = async (id) => {
    const row = looksLikeId(id) ? await store.q.getClip(id) : null;
    if (!row) throw notFound('clip', id);
    return row;
  };

  app.decorateRequest('bytesBefore', 0); // the socket's bytesRead when the upload's headers came

  // Uploads in flight per client address: a few slow clients cannot hold every connection.
  const uploading = new Map();
  const countUpload = (request, reply) => {
    const n = uploading.get(request.ip) || 0;
    if (n >= maxUploadsPerClient) {
      throw new ApiError(
        429,
        'too_many_uploads',
        `This address already has ${n} upload(s) in progress; wait for one to finish.`,
      );
    }
    uploading.set(request.ip, n + 1);
    const done = () => {
      const left = (uploading.get(request.ip) || 1) - 1;
      if (left > 0) uploading.set(request.ip, left);
      else uploading.delete(request.ip);
    };
    reply.raw.once('close', done); // answered, or the connection is gone
  };

  app.post(
    '/api/clips',
    {
      schema: { response: { 201: uploadedSchema } },
      onRequest: async (request, reply) => {
        // Refuse a declared oversize body before reading any of it (multipart envelope allowed).
        const declared = Number(request.headers['content-length']);
        if (Number.isFinite(declared) && declared > maxUploadBytes + 1024 * 1024) throw tooLarge();
        if (maxUploadsPerClient > 0) countUpload(request, reply);
        request.bytesBefore = request.raw.socket?.bytesRead ?? 0;
      },
    },
    async (request, reply) => {
      if (!request.isMultipart()) {
        throw new ApiError(415, 'unsupported_media_type', 'Send clips as multipart/form-data with one or more files.');
      }
      const staged = []; // { temp, name, format, sha256, size, summary }
      let total = 0;
      let receiving = true; // errors while reading the body are the client's (bad multipart)
      let kind = 'clip'; // the field kind=rig (sent before the files) makes the files characters
      try {
        const parts = request.parts({
          limits: { fileSize: maxUploadBytes + 1, files: MAX_FILES_PER_UPLOAD, fields: 64, fieldSize: 64 * 1024 },
        });
        for await (const part of parts) {
          if (part.type !== 'file') {
            // other form fields are ignored
            if (part.fieldname === 'kind' && part.value === 'rig') kind = 'rig';
            continue;
          }
          const name = cleanClipName(part.filename);
          const format = formatOfName(name, kind);
          if (!format) {
            throw new ApiError(
              415,
              'unsupported_format',
              `${shownName(name)}: unsupported file type; accepted: ${kind === 'rig' ? acceptedRigs : accepted}.`,
            );
          }
          const entry = { temp: await store.clips.stage(), name, format };
          staged.push(entry);
          const hash = createHash('sha256');
          const chunks = [];
          let size = 0;
          for await (const chunk of part.file) {
            size += chunk.length;
            total += chunk.length;
            if (total > maxUploadBytes) throw tooLarge();
            hash.update(chunk);
            chunks.push(chunk);
            await entry.temp.write(chunk);
          }
          if (part.file.truncated) throw tooLarge();
          const bytes = Buffer.concat(chunks, size);
          receiving = false;
          // Throws a 400 malformed_file or 415, answered by the error handler.
          const view = new Uint8Array(bytes.buffer, bytes.byteOffset, bytes.byteLength);
          // A rig (a character to retarget onto, issue #11) has no motion: its own reader checks it,
          // in the same reader processes and limits as a clip.
          entry.summary = await readUpload(summarize, view, name, request.log, kind);
          entry.sha256 = hash.digest('hex');
          entry.size = size;
          await entry.temp.flush(); // fsync now, outside the locks
          receiving = true;
        }
        receiving = false;
        if (staged.length === 0) {
          throw new ApiError(400, 'no_file', `No file in the upload; send one or more ${accepted} files.`);
        }

        const now = new Date().toISOString();
        const rows = staged.map((e) => ({
          id: randomId(16),
          token: newToken(),
          name: e.name,
          format: e.format,
          characters: e.summary.characters,
          joints: e.summary.joints,
          frames: e.summary.frames,
          fps: e.summary.fps,
          size: e.size,
          sha256: e.sha256,
          uploaded_at: now,
        }));
        // Bytes first (durable under their hash), then all rows in one transaction.
        const shas = [...new Set(staged.map((e) => e.sha256))].sort();
        await withLocks(store.withLock, shas, async () => {
          for (const e of staged) {
            if (await store.clips.has(e.sha256))
              await e.temp.discard(); // same bytes already stored
            else await e.temp.commit(e.sha256);
          }
          await store.q.insertClips(
            rows.map(({ token, characters, ...r }) => ({
              ...r,
              token_hash: sha256Hex(token),
              characters: JSON.stringify(characters),
            })),
          );
        });
        staged.length = 0;
        reply.code(201);
        return {
          clips: rows.map((r) => ({
            id: r.id,
            token: r.token,
            name: shownName(r.name),
            format: r.format,
            characters: r.characters.map(shownName),
            frames: r.frames,
            fps: r.fps,
            joints: r.joints,
            size: r.size,
            sha256: r.sha256,
          })),
        };
      } catch (err) {
        await Promise.all(staged.map((e) => e.temp.discard()));
        drainRequest(request.raw, 2 * maxUploadBytes + 1024 * 1024);
        // A body cut off past the limit is refused for its size, not for the broken multipart
        // (the parser can fail before every byte has been counted above).
        const received = (request.raw.socket?.bytesRead ?? 0) - request.bytesBefore;
        if (receiving && !(err instanceof ApiError) && !err?.syscall && received > maxUploadBytes) throw tooLarge();
        throw receiving ? asClientError(err) : err;
      }
    },
  );

  app.get('/api/clips/:id', { schema: { response: { 200: clipSchema } } }, async (request) =>
    clipJson(await findClip(request.params.id)),
  );

  app.get('/api/clips/:id/file', async (request, reply) => {
    const row = await findClip(request.params.id);
    const etag = `"${row.sha256}"`;
    reply.header('etag', etag).header('cache-control', 'private, no-cache');
    if (request.headers['if-none-match'] === etag) return reply.code(304).send();
    const body = await store.clips.stream(row.sha256); // before the headers: a store outage is a 503
    reply
      .type(contentTypeOf(row.format))
      .header('content-length', row.size)
      .header('content-disposition', contentDisposition(shownName(row.name)));
    return reply.send(body);
  });

  app.delete('/api/clips/:id', async (request) => {
    const row = await findClip(request.params.id);
    const token = tokenFrom(request.headers, 'x-clip-token');
    if (!token) {
      throw new ApiError(
        401,
        'token_required',
        'Deleting a clip needs its owner token: `Authorization: Bearer <token>` or `x-clip-token`.',
      );
    }
    if (!tokenMatches(token, row.token_hash)) {
      throw new ApiError(403, 'forbidden', 'The token does not own this clip.');
    }
    // The owner decides: shares that name the clip stay and report it under `removedClips`.
    const shares = await store.q.deleteClip(row.id);
    // The bytes go when no other clip row has the same content (a crash here leaves a file
    // no row names, which the next startup removes).
    await store.withLock(row.sha256, async () => {
      if (!(await store.q.shaInUse(row.sha256))) await store.clips.remove(row.sha256);
    });
    return { id: row.id, deleted: true, shares };
  });
}

// A parser failure (truncated or malformed multipart body, client gone) is a 400, not a 500;
// disk errors (they carry a syscall) stay server errors.
function asClientError(err) {
  if (err instanceof ApiError || err?.statusCode || err?.syscall) return err;
  return new ApiError(400, 'bad_multipart', `The multipart body could not be read: ${String(err?.message || err)}.`);
}

// RFC 6266/5987: an ASCII fallback plus the exact UTF-8 name.
function contentDisposition(name) {
  const ascii = name.replace(/[^\x20-\x7e]|["\\]/g, '_');
  const utf8 = encodeURIComponent(name).replace(/['()*]/g, (c) => '%' + c.charCodeAt(0).toString(16).toUpperCase());
  return `attachment; filename="${ascii}"; filename*=UTF-8''${utf8}`;
}

async function withLocks(withLock, keys, fn) {
  if (keys.length === 0) return fn();
  return withLock(keys[0], () => withLocks(withLock, keys.slice(1), fn));
}
