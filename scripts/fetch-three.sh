#!/usr/bin/env bash
# Fetches three.js 0.149.0 from the npm registry into third_party/three/ (the build the viewer
# inlines) and checks its digest. The repository ships the result; run this to verify or renew it.
set -euo pipefail
cd "$(dirname "$0")/.."
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
(cd "$work" && npm pack --silent three@0.149.0 > /dev/null && tar xzf three-0.149.0.tgz)
cp "$work/package/build/three.min.js" "$work/package/LICENSE" third_party/three/
echo "8a5f7249903b54d30f79f708699d2fed2d6a1d0741a4cd41377d1f01bb5a2271  third_party/three/three.min.js" |
  sha256sum --check --quiet
echo "fetch-three: third_party/three/three.min.js is three.js 0.149.0"
