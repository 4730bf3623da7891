#!/usr/bin/env bash
# Installs what `lvstab report` and its browser test need, when it is missing:
#   - Node.js and npm (Debian packages) to fetch the pinned front-end packages;
#   - third_party/npm: plotly.js (cartesian bundle, inlined into every report) and
#     playwright-core (drives the browser in the report test), versions pinned by
#     third_party/npm/package-lock.json (`npm ci`);
#   - Chromium (Debian package) for the headless-browser test.
# Idempotent: does nothing when everything is present.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
npm_dir="$root/third_party/npm"

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
apt_missing=()
command -v node >/dev/null 2>&1 || apt_missing+=(nodejs)
command -v npm >/dev/null 2>&1 || apt_missing+=(npm)
command -v chromium >/dev/null 2>&1 || apt_missing+=(chromium)
if [ ${#apt_missing[@]} -gt 0 ]; then
  echo "install-report-deps: installing ${apt_missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -qq
  "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${apt_missing[@]}"
fi

stamp="$npm_dir/node_modules/.lvstab-lock"
if [ ! -f "$stamp" ] || ! cmp -s "$stamp" "$npm_dir/package-lock.json"; then
  echo "install-report-deps: npm ci in third_party/npm"
  (cd "$npm_dir" && npm ci --no-audit --no-fund --loglevel=error)
  cp "$npm_dir/package-lock.json" "$stamp"
fi
