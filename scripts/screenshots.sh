#!/usr/bin/env bash
# Screenshots of a study's report as a reader sees it, by headless Chromium:
# the page's top, then each case's section on its own.
# Usage: scripts/screenshots.sh OUT_DIR [SHOTS_DIR]; OUT_DIR is what
# `mfstudy run` wrote (index.html in it); shots go to SHOTS_DIR
# (default OUT_DIR/screenshots), one PNG per view, 1400 × 1400.
set -euo pipefail
out=$(realpath "$1")
shots=${2:-$out/screenshots}
mkdir -p "$shots"
profile=$(mktemp -d)
trap 'rm -rf "$profile"' EXIT
# A copy of the page that shows one case's section alone when its id is the
# URL's fragment (headless Chromium paints nothing when scrolled far down a
# long page); <base> keeps the images' relative paths.
sed -e "s|<head>|<head><base href=\"file://$out/\">|" \
  -e 's|</head>|<style>body.one>:not(section.case:target){display:none}</style></head>|' \
  "$out/index.html" >"$profile/view.html"
shoot() {  # name, URL fragment, body class
  sed "s|<body>|<body class=\"$3\">|" "$profile/view.html" >"$profile/$1.html"
  chromium --headless --no-sandbox --disable-gpu --no-first-run \
    --disable-background-networking --disable-component-update --disable-sync \
    --user-data-dir="$profile/chromium" --window-size=1400,1400 --hide-scrollbars \
    --virtual-time-budget=5000 --screenshot="$shots/$1.png" \
    "file://$profile/$1.html$2" >/dev/null 2>&1
  echo "$shots/$1.png"
}
shoot top "" ""
# Case sections are the page's <section class="case" id="...">, in its order.
grep -o '<section class="case" id="[A-Za-z0-9_-]*"' "$out/index.html" |
  sed 's/.* id="\(.*\)"/\1/' |
  while read -r name; do shoot "case_$name" "#$name" one; done
