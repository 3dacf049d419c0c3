#!/usr/bin/env bash
# ctest wrapper of browser_check.mjs: skips (exit 77) only when Chromium is not installed;
# fails when Chromium is there but Node.js or playwright-core is missing.
#   tests/report/run_browser_test.sh [--screenshots DIR] [--min-figures N] FILE.html...
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
chromium=${QUADLAB_CHROMIUM:-/usr/bin/chromium}
if [[ ! -x "$chromium" ]]; then
  echo "SKIP: $chromium is not installed (scripts/install-deps.sh installs Debian's chromium)"
  exit 77
fi
if ! command -v node >/dev/null; then
  echo "FAIL: node is not installed (scripts/install-deps.sh installs nodejs)"
  exit 1
fi
if [[ ! -f "$here/node_modules/playwright-core/package.json" ]]; then
  echo "FAIL: $here/node_modules/playwright-core is missing: run scripts/install-deps.sh (npm ci --prefix tests/report)"
  exit 1
fi
exec node "$here/browser_check.mjs" "$@"
