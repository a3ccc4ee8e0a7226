#!/usr/bin/env bash
# Installs the viewer's npm packages (viewer/package.json, exact versions from
# viewer/package-lock.json: only playwright-core, which drives Debian's Chromium and downloads no
# browser) into viewer/node_modules, if they are missing or the lock file changed. Safe to run any
# number of times; `make test` runs it. Needs node and npm (scripts/ensure-deps.sh installs them).
set -euo pipefail
cd "$(dirname "$0")/../viewer"

stamp=node_modules/.mcswarm-package-lock.sha256
wanted=$(sha256sum package-lock.json | cut -d' ' -f1)
if [[ -f "$stamp" && "$(cat "$stamp")" == "$wanted" && -f node_modules/playwright-core/package.json ]]; then
  exit 0
fi
command -v npm >/dev/null || { echo "mcswarm: npm is missing: run scripts/ensure-deps.sh first" >&2; exit 1; }
echo "mcswarm: installing the viewer's npm packages (npm ci in viewer/)"
# playwright-core has no install scripts and never downloads a browser; --ignore-scripts makes sure.
npm ci --no-audit --no-fund --ignore-scripts --loglevel=error
echo "$wanted" > "$stamp"
