// Sharing a finished result (core/share/share-api.js does the HTTP): upload the clips the
// server does not hold yet, then create the share with everything needed to reproduce the
// result elsewhere. share-api keeps the clips' owner tokens (the share presents them) and the
// share's own token (shareToken(id), deleteShare(id)). No React here.
//
//   shareResult({ files, doc, live, title }, { onStage }) -> { ok, id, url, link } | { ok: false, message }
//   deleteSharedLink(link) -> { ok, message }   (the "Delete link" button)
//     files: [{ name, bytes: Uint8Array }] (project.files, in the characters' order)
//     doc:   the editor document (characters, settings, edits)
//     live:  the finished run: { frames, vertices, positions: Float32Array, report, windows, keyframes }
//     onStage(label) is called before each network step (for the progress bar).
//
// The share: scene = { characters (everything the document holds per character), title, fps,
// pins (doc.pins: the pinned contacts; in the scene, which the server stores as it is), report (the
// run's measures, shown at once when the share is opened), windows, keyframes,
// solverSettings (what the solver was given, for tools) } (+ clips, files from share-api),
// settings = doc.settings, edits = doc.edits, result = the solved positions (Float32).
// The performers' own characters (targets, issue #11) go as rig uploads (`rigs`) and
// scene.targets = per character null or { rig: index into rigs, file, mapping (target joint ->
// source joint or null) }.
import { createShare, uploadClips, deleteShare, shareIdFromPath } from '../../../core/share/share-api.js';
import { sharedCharacters, solverSettings } from '../../../core/editor/document.js';
import { sharedTargets } from '../model/targets.js';
import { sharedProps } from '../../../core/share/share-props.js';

export const SHARE_FPS = 30;

/** The share's body (before share-api adds the clip ids): pure, for tests and tools. */
export function sharePayload({ files, doc, live, title = '', takes = {}, targets = [], props = [] }) {
  const rigs = [];
  const shared = sharedTargets(targets).map((t, c) => {
    if (!t) return null;
    rigs.push({ name: t.file, bytes: targets[c].bytes });
    return { ...t, rig: rigs.length - 1 };
  });
  return {
    files,
    rigs,
    scene: {
      ...(rigs.length ? { targets: shared } : {}),
      ...(props.length ? { props: sharedProps(props) } : {}),
      characters: sharedCharacters(doc),
      pins: doc.pins ?? [],
      title,
      takes,
      fps: SHARE_FPS,
      report: live.report,
      windows: live.windows ?? [],
      keyframes: live.keyframes ?? [],
      solverSettings: solverSettings(doc),
    },
    settings: doc.settings,
    edits: doc.edits,
    result: { positions: live.positions, frames: live.frames, vertices: live.vertices },
  };
}

/** A failed share -> a sentence for the message bar. */
export function shareErrorText(e) {
  const m = String(e?.message ?? e);
  if (e instanceof TypeError || /failed to fetch|networkerror|load failed/i.test(m)) {
    return 'Could not share: the server cannot be reached. Check the connection and try again.';
  }
  // the limit and its setting, as the server (413) or share-api (before sending) words them
  if (/MAX_UPLOAD_MB/.test(m)) return `Could not share: ${m.replace(/^(upload|share): /, '')}`;
  if (/too large|payload_too_large|413|too_many_parts/i.test(m)) {
    return `Could not share: the server refuses something this large (${m.replace(/^(upload|share): /, '')}).`;
  }
  if (/rate_limited|429|too many requests/i.test(m))
    return 'Could not share: too many requests just now. Try again in a minute.';
  return `Could not share: ${m}`;
}

export async function shareResult({ files, doc, live, title, takes, targets, props }, { onStage = () => {} } = {}) {
  if (!doc || !files?.length) return { ok: false, message: 'Nothing to share: open clips first.' };
  if (!live?.report)
    return { ok: false, message: 'Only a finished result can be shared: wait for the solve to finish.' };
  const payload = sharePayload({ files, doc, live, title, takes, targets, props });
  try {
    onStage('Uploading the clips');
    await uploadClips(files); // only what the server does not hold yet; createShare reuses the ids
    onStage('Creating the share link');
    const { id, url } = await createShare(payload);
    return { ok: true, id, url, link: new URL(url, window.location.origin).href };
  } catch (e) {
    return { ok: false, message: shareErrorText(e) };
  }
}

/** "Delete link": the share made here, deleted with the token this browser kept. -> { ok, message } */
export async function deleteSharedLink(link) {
  const id = shareIdFromPath(new URL(link, window.location.origin).pathname);
  try {
    await deleteShare(id);
    return { ok: true, message: 'The share link is deleted: it no longer opens.' };
  } catch (e) {
    const m = String(e?.message ?? e).replace(/^share: /, '');
    return { ok: false, message: `Could not delete the share link: ${m}` };
  }
}
