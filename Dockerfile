# Duet: one image that builds and serves everything.
# SPDX-License-Identifier: GPL-3.0-or-later
#
#   docker build -t duet .
#   docker run -p 8080:8080 -v duet-data:/data duet
#
# That is the embedded store (SQLite and files in /data, one process). docker-compose.yml runs
# this image twice behind nginx on PostgreSQL and SeaweedFS instead (docker compose up --build).
#
# The build stage installs the toolchain with the project's own scripts/setup.sh (Debian 12
# packages: emscripten, Eigen, CGAL, Boost, Debian's Rust for wasm32, GoogleTest, CMake,
# Ninja, clang-format; npm ci) and builds with scripts/build.mjs, exactly as a developer machine does.
# The node image has no rustup: Debian's cargo builds the host crate too.

FROM node:20-bookworm AS build
ENV DEBIAN_FRONTEND=noninteractive \
    CI=true
WORKDIR /app
# toolchain and npm dependencies first (cached while package files and setup.sh are unchanged)
COPY package.json package-lock.json ./
COPY scripts/setup.sh scripts/setup.sh
RUN bash scripts/setup.sh && rm -rf /var/lib/apt/lists/*
COPY . .
RUN node scripts/build.mjs \
 && npm prune --omit=dev --no-audit --no-fund

FROM node:20-bookworm-slim AS runtime
ENV NODE_ENV=production \
    HOST=0.0.0.0 \
    PORT=8080 \
    DATA_DIR=/data \
    MAX_UPLOAD_MB=64 \
    MAX_FRAMES=500000
WORKDIR /app
COPY --from=build /app/package.json /app/package-lock.json ./
COPY --from=build /app/node_modules ./node_modules
COPY --from=build /app/bin ./bin
COPY --from=build /app/server ./server
COPY --from=build /app/core ./core
COPY --from=build /app/public ./public
COPY --from=build /app/build/web ./build/web
COPY --from=build /app/build/native/duet-native ./build/native/duet-native
RUN mkdir -p /data && chown node:node /data
USER node
VOLUME ["/data"]
EXPOSE 8080
CMD ["node", "server/main.js"]
