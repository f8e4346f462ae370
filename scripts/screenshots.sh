#!/usr/bin/env bash
# Screenshots of a study's report as a reader sees it, by headless Chromium:
# the page's top, then each case's section (the page scrolled to its anchor).
# Usage: scripts/screenshots.sh OUT_DIR [SHOTS_DIR]; OUT_DIR is what
# `mfstudy run` wrote (index.html in it); shots go to SHOTS_DIR
# (default OUT_DIR/screenshots), one PNG per view, 1400 × 1400.
set -euo pipefail
out=$(realpath "$1")
shots=${2:-$out/screenshots}
mkdir -p "$shots"
profile=$(mktemp -d)
trap 'rm -rf "$profile"' EXIT
shoot() {  # name, URL fragment
  chromium --headless --no-sandbox --disable-gpu --no-first-run \
    --disable-background-networking --disable-component-update --disable-sync \
    --user-data-dir="$profile" --window-size=1400,1400 --hide-scrollbars \
    --virtual-time-budget=5000 --screenshot="$shots/$1.png" \
    "file://$out/index.html$2" >/dev/null 2>&1
  echo "$shots/$1.png"
}
shoot top ""
# Case anchors are the <h2 id="..."> of the page, in its order.
grep -o '<h2 id="[A-Za-z0-9_-]*"' "$out/index.html" | sed 's/<h2 id="\(.*\)"/\1/' |
  while read -r name; do shoot "case_$name" "#$name"; done
