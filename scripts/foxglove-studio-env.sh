#!/usr/bin/env bash
# Installs what the Foxglove Studio test needs (tests/tests/foxglove_studio.rs, which drives
# Foxglove Studio 1.48 in headless Chromium, tests/foxglove/studio/):
# - Chromium, from the Debian package archive if missing (`chromium`; CHROMIUM overrides the
#   browser used),
# - the npm packages, pinned, into the project-local folder <repo>/.foxglove-env/studio
#   (FOXGLOVE_STUDIO_ENV overrides): @foxglove/studio-base 1.48.0 (the app, a prebuilt
#   browser bundle: tests/foxglove/studio/index.html is the page around it, no build step),
#   React 17.0.2 (the bundle's two externals) and puppeteer-core (the DevTools protocol
#   client; it downloads no browser).
# Idempotent: when the folder already holds the pinned versions it goes on at once. About
# 250 MB; measured on this 2-core machine: 42 s for the npm packages, 1.5 min for Chromium.
# When something cannot be installed it writes the reason to <folder>/UNAVAILABLE and exits 0,
# so that the test skips and says why; a later successful run removes the file.
# Usage: scripts/foxglove-studio-env.sh      (prints the node_modules folder, or the reason)
set -uo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
dir="${FOXGLOVE_STUDIO_ENV:-$root/.foxglove-env/studio}"
packages=("@foxglove/studio-base@1.48.0" "react@17.0.2" "react-dom@17.0.2" "puppeteer-core@26.3.0")
mkdir -p "$dir"

unavailable() {
  echo "$1" > "$dir/UNAVAILABLE"
  echo "foxglove-studio-env: not installed: $1" >&2
  exit 0
}

if ! command -v "${CHROMIUM:-chromium}" >/dev/null; then
  { apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null; } ||
    unavailable "the Debian package chromium did not install"
fi
command -v node >/dev/null && command -v npm >/dev/null ||
  unavailable "node and npm are missing (scripts/foxglove-env.sh installs them)"

installed() {
  node -e "
    const want = process.argv.slice(1);
    for (const p of want) {
      const at = p.lastIndexOf('@');
      const v = require('$dir/node_modules/' + p.slice(0, at) + '/package.json').version;
      if (v !== p.slice(at + 1)) process.exit(1);
    }" "${packages[@]}" 2>/dev/null
}
if ! installed; then
  # a package.json of its own, so that npm installs here and not into a parent folder
  [[ -f "$dir/package.json" ]] || echo '{"name": "snn-foxglove-studio", "private": true}' > "$dir/package.json"
  npm install --prefix "$dir" --no-audit --no-fund --loglevel=error --save-exact "${packages[@]}" >/dev/null ||
    unavailable "npm install ${packages[*]} failed"
  installed || unavailable "the installed npm packages are not the pinned versions"
fi
[[ -f "$dir/node_modules/@foxglove/studio-base/assets/index.js" ]] ||
  unavailable "@foxglove/studio-base 1.48.0 has no assets/index.js"
rm -f "$dir/UNAVAILABLE"
echo "$dir/node_modules"
