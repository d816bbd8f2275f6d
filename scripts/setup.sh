#!/usr/bin/env bash
# Duet set-up: install what a fresh Debian 12 machine lacks, quickly do nothing otherwise.
# SPDX-License-Identifier: GPL-3.0-or-later
#
#   bash scripts/setup.sh [--test]
#
# - Debian packages for the engine build (emscripten, Eigen, CGAL, Boost, Debian's Rust with
#   the std sources for wasm32, lld, GoogleTest, CMake, Ninja, g++, clang-format, pkg-config);
#   with --test also chromium for the Playwright tests, postgresql-15 for the server-pg suite, and
#   blender with python3-numpy (its glTF importer reads our exported GLB back in an e2e test).
#   Checked with dpkg -s; apt-get runs only when something is missing.
# - With --test: SeaweedFS's weed (the S3 store of the server-pg suite), built once per machine
#   into ~/.cache/duet by scripts/build-weed.sh (minutes the first time, nothing afterwards).
# - rustup's host toolchain is used when present (~/.cargo/bin); otherwise Debian's cargo
#   builds the host crate too.
# - npm ci only when node_modules is missing or older than package-lock.json; then checks
#   that better-sqlite3's native addon loads, and rebuilds it if not.
# Prints the versions of the tools. Works as root, or with sudo when not root.
set -euo pipefail
cd "$(dirname "$0")/.."

WANT_TEST=0
for a in "$@"; do
  case "$a" in
    --test) WANT_TEST=1 ;;
    -h|--help) sed -n '2,18p' "$0"; exit 0 ;;
    *) echo "setup: unknown argument $a" >&2; exit 2 ;;
  esac
done

say() { printf 'setup: %s\n' "$*"; }
die() { printf 'setup: error: %s\n' "$*" >&2; exit 1; }

SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then SUDO="sudo"; fi
fi

# Keep this list in step with the Dockerfile.
PKGS=(emscripten libeigen3-dev libcgal-dev libboost-dev rustc-web cargo-web rust-web-src lld-22
      googletest libgtest-dev cmake ninja-build g++ clang-format ca-certificates)
if [ "$WANT_TEST" -eq 1 ]; then PKGS+=(chromium postgresql-15 blender python3-numpy); fi

missing=()
for p in "${PKGS[@]}"; do
  if ! dpkg -s "$p" >/dev/null 2>&1 || ! dpkg -s "$p" 2>/dev/null | grep -q '^Status: install ok installed'; then
    missing+=("$p")
  fi
done

if [ "${#missing[@]}" -gt 0 ]; then
  if [ "$(id -u)" -ne 0 ] && [ -z "$SUDO" ]; then
    die "missing Debian packages (${missing[*]}) and not root without sudo: install them as root"
  fi
  say "installing: ${missing[*]}"
  t0=$SECONDS
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/tmp/duet-apt.log 2>&1 \
    || { tail -20 /tmp/duet-apt.log >&2; die "apt-get install failed (log: /tmp/duet-apt.log)"; }
  say "apt-get took $((SECONDS - t0)) s"
else
  say "Debian packages present"
fi

# node and npm come with the machine (or the node:20 image)
command -v node >/dev/null 2>&1 || die "node is missing (Node >= 20 is required)"
node -e 'process.exit(Number(process.versions.node.split(".")[0]) >= 20 ? 0 : 1)' \
  || die "Node $(node --version) is too old: Node >= 20 is required"

# npm 11 (vite 8 needs it; the node:20 image ships npm 10)
if [ "$(npm --version | cut -d. -f1)" -lt 11 ]; then
  say "installing npm 11"
  $SUDO npm install -g npm@11 --no-audit --no-fund --loglevel=error
fi

# npm dependencies
if [ ! -d node_modules ] || [ package-lock.json -nt node_modules ] || [ ! -f node_modules/.package-lock.json ]; then
  say "npm ci"
  t0=$SECONDS
  npm ci --no-audit --no-fund --loglevel=error
  touch node_modules
  say "npm ci took $((SECONDS - t0)) s"
else
  say "node_modules up to date"
fi

# better-sqlite3 is a native addon: with npm 11's install-script approvals its build may
# have been skipped. Loading it is the real check.
if [ -d node_modules/better-sqlite3 ]; then
  if ! node -e "new (require('better-sqlite3'))(':memory:').prepare('select 1').get()" >/dev/null 2>&1; then
    say "rebuilding better-sqlite3"
    npm rebuild better-sqlite3 --loglevel=error
    node -e "new (require('better-sqlite3'))(':memory:').prepare('select 1').get()" \
      || die "better-sqlite3 does not load after npm rebuild"
  fi
fi

# rustup's toolchain (if any) for the host crate; Debian's for wasm32
HOST_CARGO="${CARGO_HOME:-$HOME/.cargo}/bin/cargo"
[ -x "$HOST_CARGO" ] || HOST_CARGO="$(command -v cargo || true)"
[ -n "$HOST_CARGO" ] || die "no cargo found"

v() { "$@" 2>/dev/null | head -n1 || echo "unavailable"; }
say "versions:"
echo "  node   $(node --version), npm $(npm --version)"
echo "  emcc   $(NODE_PATH=/usr/share/nodejs v emcc --version)"
echo "  rustc  $(v /usr/bin/rustc --version) (Debian, wasm32)"
echo "  cargo  $(v /usr/bin/cargo --version) (Debian, wasm32); host: $(v "$HOST_CARGO" --version)"
echo "  cmake  $(v cmake --version)"
echo "  ninja  $(v ninja --version)"
echo "  c++    $(v c++ --version)"
if [ "$WANT_TEST" -eq 1 ]; then
  echo "  chromium $(v chromium --version)"
  echo "  postgres $(v /usr/lib/postgresql/15/bin/postgres --version)"
  echo "  blender  $(v blender --version)"
  t0=$SECONDS
  WEED=$(bash scripts/build-weed.sh) || die "building SeaweedFS failed (scripts/build-weed.sh)"
  echo "  weed     $(v "$WEED" version) ($WEED, $((SECONDS - t0)) s)"
fi
