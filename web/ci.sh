#!/usr/bin/env bash
# Browser tests of `stablegrasp serve` (issue 11), called by .ci/run after `cargo test
# --release`: Debian's Chromium (installed if missing; CI runs as root), playwright-core from
# the lock file, the release binary serving on a free loopback port for the length of the run.
# Screenshots go to target/screenshots/.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
need=()
[ -x /usr/bin/chromium ] || need+=(chromium)
command -v npm >/dev/null 2>&1 || need+=(nodejs npm)
if [ ${#need[@]} -gt 0 ]; then
  apt-get update -q
  DEBIAN_FRONTEND=noninteractive apt-get install -y -q "${need[@]}"
fi
(cd web && npm ci --no-audit --no-fund --loglevel=error)
bin="$root/target/release/stablegrasp"
[ -x "$bin" ] || cargo build --release
log=$(mktemp)
# Port 0: the system picks a free port; the server prints its URL once it listens.
"$bin" serve --port 0 >"$log" 2>&1 &
server=$!
trap 'kill "$server" 2>/dev/null || true; rm -f "$log"' EXIT
url=""
for _ in $(seq 1 100); do
  url=$(grep -o 'http://[^ ]*' "$log" || true)
  [ -n "$url" ] && break
  kill -0 "$server" 2>/dev/null || { cat "$log"; echo "the server did not start" >&2; exit 1; }
  sleep 0.1
done
[ -n "$url" ] || { cat "$log"; echo "the server printed no URL" >&2; exit 1; }
echo "browser tests against $url"
mkdir -p "$root/target/screenshots"
cd web
EXPLORER_URL="$url" STABLEGRASP_BIN="$bin" SCREENSHOTS="$root/target/screenshots" \
  node --test --test-concurrency=1 tests/
