// Shares through the server's API (server/README.md): upload the clips a scene names (once per
// file: the server stores content-addressed; in as few requests as its MAX_UPLOAD_MB allows),
// create a share with the settings, the posture edits and the solved result (Float32 positions as
// base64), open one again, delete one.
// Runs in the browser and in Node 20 (fetch, FormData and Blob are global there).
//
// Owner tokens: the server lets a share name only clips whose owner token it presents, and
// answers each upload and each share with a token shown once. They are kept here, per clip id
// and per share id, in localStorage when there is one (so a reload can still delete them), in
// memory otherwise.

const KNOWN = new Map(); // sha256 of the bytes -> clip id, for this page's lifetime
const CLIP_TOKENS = 'duet.clipTokens';
const SHARE_TOKENS = 'duet.shareTokens';

const memory = new Map();
function tokenBook(key) {
  const storage = typeof localStorage !== 'undefined' ? localStorage : null;
  const read = () => {
    if (!storage) return memory.get(key) ?? {};
    try {
      return JSON.parse(storage.getItem(key) ?? '{}') ?? {};
    } catch {
      return {};
    }
  };
  const write = (book) => {
    if (!storage) {
      memory.set(key, book);
      return;
    }
    try {
      storage.setItem(key, JSON.stringify(book));
    } catch {
      memory.set(key, book);
    } // quota, private mode
  };
  return {
    get: (id) => {
      const book = read();
      return Object.hasOwn(book, id) ? book[id] : null;
    },
    set: (id, token) => write({ ...read(), [id]: token }),
    forget: (id) => {
      const book = read();
      delete book[id];
      write(book);
    },
  };
}
const clipTokens = tokenBook(CLIP_TOKENS);
const shareTokens = tokenBook(SHARE_TOKENS);

/** The owner token of a clip this browser uploaded, or null. */
export const clipToken = (clipId) => clipTokens.get(clipId);
/** The owner token of a share this browser made, or null. */
export const shareToken = (shareId) => shareTokens.get(shareId);

async function sha256Hex(bytes) {
  const digest = await crypto.subtle.digest('SHA-256', bytes);
  return Array.from(new Uint8Array(digest), (b) => b.toString(16).padStart(2, '0')).join('');
}

export function float32ToBase64(f32) {
  const bytes = new Uint8Array(f32.buffer, f32.byteOffset, f32.byteLength);
  let s = '';
  for (let i = 0; i < bytes.length; i += 0x8000) s += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
  return btoa(s);
}

export function base64ToFloat32(b64) {
  const s = atob(b64);
  const bytes = new Uint8Array(s.length);
  for (let i = 0; i < s.length; i++) bytes[i] = s.charCodeAt(i);
  return new Float32Array(bytes.buffer);
}

async function check(res, what) {
  if (res.ok) return res.json();
  let detail = `${res.status} ${res.statusText}`;
  try {
    const body = await res.json();
    detail = body.detail || body.error || detail;
  } catch {
    /* not JSON */
  }
  throw new Error(`${what}: ${detail}`);
}

const LIMITS_ASKED = new Map(); // base -> promise of the server's { maxUploadMb, maxFrames } (or {})

/** The server's limits (GET /api/limits), asked once per server; {} from one that does not say. */
export function serverLimits(base = '') {
  if (!LIMITS_ASKED.has(base)) {
    const asked = fetch(`${base}/api/limits`)
      .then((res) => (res.ok ? res.json() : {}))
      .catch(() => ({}));
    LIMITS_ASKED.set(base, asked);
  }
  return LIMITS_ASKED.get(base);
}

/**
 * The files in requests of at most maxBytes together (the server's MAX_UPLOAD_MB counts all the
 * files of one request), in order; one file larger than that alone is an Error naming the limit
 * and the setting (the server would refuse it with 413 after it was sent).
 */
export function uploadGroups(files, maxBytes) {
  const groups = [];
  let group = [],
    bytes = 0;
  for (const f of files) {
    if (f.bytes.length > maxBytes) {
      const mb = (n) => (n / (1024 * 1024)).toFixed(1).replace(/\.0$/, '');
      throw new Error(
        `upload: ${f.name} is ${mb(f.bytes.length)} MB, more than the limit of ${mb(maxBytes)} MB ` +
          `(the server's MAX_UPLOAD_MB setting)`,
      );
    }
    if (group.length && bytes + f.bytes.length > maxBytes) {
      groups.push(group);
      group = [];
      bytes = 0;
    }
    group.push(f);
    bytes += f.bytes.length;
  }
  if (group.length) groups.push(group);
  return groups;
}

/**
 * uploadClips([{ name, bytes: Uint8Array }], { base, kind }) -> [clipId] in the same order; files
 * already uploaded from this page are not sent again. kind 'rig': the files are characters
 * (GLB/glTF/FBX/BVH rigs, checked by the server with core/rig/read-rig.js). The files go in as
 * few requests as the server's MAX_UPLOAD_MB allows (a 10-minute pair is two 48 MB files: two
 * requests under the default 64 MB); a server that does not state it gets them all in one.
 */
export async function uploadClips(files, { base = '', kind = 'clip' } = {}) {
  const hashes = (await Promise.all(files.map((f) => sha256Hex(f.bytes)))).map((h) => `${kind}:${h}`);
  const missing = files.filter((f, i) => !KNOWN.has(hashes[i]));
  if (missing.length) {
    const { maxUploadMb } = await serverLimits(base);
    const groups = maxUploadMb > 0 ? uploadGroups(missing, Math.floor(maxUploadMb * 1024 * 1024)) : [missing];
    for (const group of groups) {
      const form = new FormData();
      if (kind !== 'clip') form.append('kind', kind); // before the files: the server reads it first
      group.forEach((f) => form.append('clips', new Blob([f.bytes]), f.name));
      const { clips } = await check(await fetch(`${base}/api/clips`, { method: 'POST', body: form }), 'upload');
      clips.forEach((c, i) => {
        KNOWN.set(hashes[files.indexOf(group[i])], c.id);
        clipTokens.set(c.id, c.token);
      });
    }
  }
  return hashes.map((h) => KNOWN.get(h));
}

/**
 * createShare({ files, rigs, scene, settings, edits, result: { positions: Float32Array, frames, vertices } })
 * -> { id, url, token }. scene: anything the editor needs to rebuild the scene besides the clips
 * (character names, time offsets, units); the clips are uploaded first, and the share presents
 * their owner tokens. The share's own token is kept (shareToken(id), deleteShare(id)).
 * rigs ([{ name, bytes }], the performers' own characters) are uploaded as kind 'rig' and
 * named after the clips in scene.clips (so the server checks them as it checks clips), their
 * ids listed in scene.rigs.
 */
export async function createShare(
  { files, rigs = [], scene = {}, settings = {}, edits = [], result = null },
  { base = '' } = {},
) {
  const encoded = result && {
    encoding: 'f32-base64',
    frames: result.frames,
    vertices: result.vertices,
    data: float32ToBase64(result.positions),
  };
  const post = (clipIds, rigIds) => {
    const clips = [...clipIds, ...rigIds];
    return fetch(`${base}/api/shares`, {
      method: 'POST',
      headers: { 'content-type': 'application/json' },
      body: JSON.stringify({
        scene: {
          ...scene,
          clips,
          files: [...files, ...rigs].map((f) => f.name),
          ...(rigIds.length ? { rigs: rigIds } : {}),
        },
        clipTokens: Object.fromEntries(clips.map((id) => [id, clipTokens.get(id)]).filter(([, t]) => t)),
        settings,
        edits,
        result: encoded,
      }),
    });
  };
  const upload = async () => [
    await uploadClips(files, { base }),
    rigs.length ? await uploadClips(rigs, { base, kind: 'rig' }) : [],
  ];
  let [clipIds, rigIds] = await upload();
  let res = await post(clipIds, rigIds);
  if (res.status === 404 || res.status === 403) {
    // A clip this page uploaded earlier was deleted since, or its token is gone (storage
    // cleared): upload those files again, once, as new clips.
    const stale = new Set();
    await Promise.all(
      [...clipIds, ...rigIds].map(async (id) => {
        const gone = (await fetch(`${base}/api/clips/${encodeURIComponent(id)}`)).status === 404;
        if (gone || !clipTokens.get(id)) stale.add(id);
      }),
    );
    for (const [hash, id] of KNOWN) if (stale.has(id)) KNOWN.delete(hash);
    [clipIds, rigIds] = await upload();
    res = await post(clipIds, rigIds);
  }
  const share = await check(res, 'share');
  if (share.token) shareTokens.set(share.id, share.token);
  return share;
}

/** deleteShare(id) with the token this browser kept (or `token`) -> { id, deleted: true }. */
export async function deleteShare(id, { base = '', token = shareTokens.get(id) } = {}) {
  if (!token) throw new Error('share: this browser holds no owner token for that share');
  const res = await fetch(`${base}/api/shares/${encodeURIComponent(id)}`, {
    method: 'DELETE',
    headers: { authorization: `Bearer ${token}` },
  });
  const done = await check(res, 'share');
  shareTokens.forget(id);
  return done;
}

/**
 * loadShare(id) -> { scene, settings, edits, result: { frames, vertices, positions } | null, files: [{ name, bytes }],
 * rigs: [{ id, name, bytes }] } (files: the clips; rigs: the characters in scene.rigs, in that order).
 */
export async function loadShare(id, { base = '' } = {}) {
  const share = await check(await fetch(`${base}/api/shares/${encodeURIComponent(id)}`), 'share');
  const removed = share.removedClips ?? [];
  if (removed.length) {
    const names = removed.map((c) => share.scene.files?.[share.scene.clips.indexOf(c)] ?? c);
    throw new Error(
      `share: clip removed by its owner (${names.join(', ')}); ` + 'the shared result cannot be shown without it',
    );
  }
  const files = await Promise.all(
    share.scene.clips.map(async (clipId, i) => {
      const res = await fetch(`${base}/api/clips/${encodeURIComponent(clipId)}/file`);
      if (!res.ok) throw new Error(`share: clip ${clipId} is no longer stored`);
      return { name: share.scene.files?.[i] ?? `${clipId}.bvh`, bytes: new Uint8Array(await res.arrayBuffer()) };
    }),
  );
  const result = share.result
    ? { frames: share.result.frames, vertices: share.result.vertices, positions: base64ToFloat32(share.result.data) }
    : null;
  const rigIds = Array.isArray(share.scene.rigs) ? share.scene.rigs : [];
  const isRig = share.scene.clips.map((c) => rigIds.includes(c));
  const rigs = rigIds
    .map((rid) => {
      const i = share.scene.clips.indexOf(rid);
      return { id: rid, name: files[i]?.name ?? `${rid}.glb`, bytes: files[i]?.bytes };
    })
    .filter((r) => r.bytes);
  return { ...share, result, files: files.filter((_, i) => !isRig[i]), rigs };
}

/** The share id of a /s/<id> path, or null. */
export function shareIdFromPath(pathname) {
  const m = /^\/s\/([A-Za-z0-9_-]{16,})\/?$/.exec(pathname);
  return m ? m[1] : null;
}
