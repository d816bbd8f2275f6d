// GET /api/health -> { ok: true, version }
// GET /api/limits -> { maxUploadMb, maxFrames }: the deployment's limits (settings.js), which the
//   editor applies before it sends anything (a take over maxFrames is refused as the server would).
export default function healthRoutes(app, { version, maxUploadMb, maxFrames }) {
  app.get('/api/health', async () => ({ ok: true, version }));
  app.get('/api/limits', async () => ({ maxUploadMb, maxFrames }));
}
