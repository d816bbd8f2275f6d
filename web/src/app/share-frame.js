// The frame a share link opens at (issue #17): it rides in the link's fragment, `#frame=N`, so
// links made before it still open (at frame 0), the server and the stored share never see it,
// and the upload is untouched. Pure functions, no React.
//
//   linkAtFrame(link, frame) -> the link with `#frame=N` (N a whole frame >= 0)
//   frameOfLink(hash) -> the frame a location's hash names, or null (none, or not a whole frame)

const FRAME_HASH = /^#frame=(\d+)$/;

export function linkAtFrame(link, frame) {
  const url = new URL(link);
  url.hash = `frame=${Math.max(0, Math.round(frame) || 0)}`;
  return url.href;
}

export function frameOfLink(hash) {
  const m = FRAME_HASH.exec(hash ?? '');
  return m ? Number(m[1]) : null;
}
