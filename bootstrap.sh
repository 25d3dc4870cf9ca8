#!/usr/bin/env bash
# Set Tabula up on a fresh machine, then run the main job on a bundled example.
# Installs the Debian packages Tabula uses (WordNet 3.0, graphviz, spin; chromium for the studio's browser
# tests) when apt-get is available and we are root, installs Tabula with its test tools (Playwright drives
# the system chromium: no browser is downloaded), and synthesizes the groceries example.
set -euo pipefail
cd "$(dirname "$0")"
if command -v apt-get >/dev/null 2>&1 && [ "$(id -u)" = 0 ]; then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq >/dev/null
  apt-get install -y -qq wordnet-base wordnet-sense-index graphviz spin chromium >/dev/null
else
  echo "bootstrap: not root or no apt-get: install wordnet-base wordnet-sense-index graphviz spin chromium yourself" >&2
fi
python3 -m pip install -q --disable-pip-version-check -e '.[test]'
if [ "${TABULA_BOOTSTRAP_NO_DEMO:-}" = "" ]; then
  tabula synthesize examples/groceries.json
fi
