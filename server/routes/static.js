// The built web app (Vite output in build/web): static files with the right cache rules, and
// the SPA route /s/:id answered with index.html (the page then fetches /api/shares/:id).
// Without a build the server still starts and answers the app's pages with a 503.
import fs from 'node:fs';
import path from 'node:path';
import fastifyStatic from '@fastify/static';
import { cacheControlFor, NO_CACHE } from '../headers.js';
import { ApiError } from '../errors.js';

const DOCUMENTATION = /\.(md|markdown)$/i;

export default async function staticRoutes(app, { staticDir }) {
  const built = Boolean(staticDir) && fs.existsSync(path.join(staticDir, 'index.html'));
  if (!built) {
    const notBuilt = async () => {
      throw new ApiError(
        503,
        'not_built',
        `The web app is not built (no index.html in ${staticDir || 'the static folder'}): ` +
          'run `npm run build`, then restart the server.',
      );
    };
    app.get('/', notBuilt);
    app.get('/index.html', notBuilt);
    app.get('/s/:id', notBuilt);
    return;
  }

  const root = path.resolve(staticDir);
  await app.register(fastifyStatic, {
    root,
    wildcard: true,
    index: ['index.html'],
    cacheControl: false, // set below, per file
    dotfiles: 'ignore',
    // build/web is the app plus a copy of public/, which carries its README: documentation is
    // not part of the app (and says how the server is laid out), so it is not served.
    allowedPath: (pathname) => !DOCUMENTATION.test(pathname),
    setHeaders(reply, filePath) {
      const rel = path.isAbsolute(filePath) ? path.relative(root, filePath) : filePath;
      reply.header('cache-control', cacheControlFor(rel));
      if (filePath.endsWith('.wasm')) reply.header('content-type', 'application/wasm');
    },
  });

  app.get('/s/:id', async (request, reply) => {
    reply.header('cache-control', NO_CACHE);
    return reply.sendFile('index.html', root, { cacheControl: false });
  });
}
