// GET /api/health -> { ok: true, version }
export default function healthRoutes(app, { version }) {
  app.get('/api/health', async () => ({ ok: true, version }));
}
