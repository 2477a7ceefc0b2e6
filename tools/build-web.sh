#!/usr/bin/env bash
# Builds the live view's page (web/ -> web/dist) from the locked npm
# dependencies. Idempotent: skips npm ci while node_modules matches the lock,
# and the build while dist/ is newer than every source.
set -euo pipefail
cd "$(dirname "$0")/../web"
if ! command -v npm >/dev/null; then
  echo "build-web: npm is missing (tools/setup.sh installs nodejs and npm)" >&2
  exit 1
fi
if [[ ! -f node_modules/.package-lock.json || package-lock.json -nt node_modules/.package-lock.json ]]; then
  npm ci --no-audit --no-fund
fi
if [[ -f dist/index.html && -f dist/app.js ]] &&
   [[ -z "$(find index.html build.mjs package-lock.json src -newer dist/app.js -print -quit)" ]]; then
  echo "build-web: web/dist is up to date"
  exit 0
fi
npm run build
echo "build-web: built web/dist"
