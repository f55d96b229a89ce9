#!/usr/bin/env bash
# Regenerates docs/validation/ (validation.md and its plots) from the current
# program: run it after a change of the model, and commit the result with
# the reason (the test app.validate fails while the committed report is stale).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
build/app/derail validate --out "$out/v"
cp "$out/v/validation.md" docs/validation/validation.md
rm -f docs/validation/plots/*.png
mkdir -p docs/validation/plots
cp "$out"/v/plots/*.png docs/validation/plots/
echo "docs/validation/ regenerated"
