// The Share hook: receives everything needed to reproduce a result elsewhere. Sharing is wired
// by the server side next; until then it says so. Keep the payload shape:
//   { files: [{ name, bytes: Uint8Array }], characters: [{ name, unitMeters, offset }],
//     settings (the solver settings object, edits included), edits (the editor's edit list),
//     live: { frames, vertices, positions: Float32Array, report } | null }
export async function shareResult(payload) {
  void payload;
  return { ok: false, message: 'Sharing is not available yet.' };
}
