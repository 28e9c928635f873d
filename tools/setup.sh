#!/usr/bin/env bash
# Installs what the test suite runs besides Rust: the npm packages of tests/interop (the
# Khronos glTF-Validator, three.js and playwright-core, pinned by its package-lock.json)
# and, where it is missing, Debian's Chromium for the browser tests of `view`.
set -euo pipefail
cd "$(dirname "$0")/.."

npm ci --prefix tests/interop --no-audit --no-fund --loglevel=error

chromium="${CHROMIUM:-/usr/bin/chromium}"
if [ ! -x "$chromium" ]; then
  echo "setup: installing Debian's chromium for the browser tests" >&2
  sudo=""
  if [ "$(id -u)" != 0 ]; then sudo="sudo"; fi
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq chromium >/dev/null
fi
"$chromium" --version
