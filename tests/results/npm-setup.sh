#!/usr/bin/env bash
# npm-setup.sh DIR: the npm packages the MCAP test reads with, installed into DIR (under the build
# directory), pinned; nothing is done when they are there already.
set -euo pipefail
dir=$1
pkgs=(@mcap/core@2.2.2 @foxglove/schemas@2.1.0 fzstd@0.1.1 ajv@8.17.1)
stamp="$dir/.installed-$(printf '%s\n' "${pkgs[@]}" | md5sum | cut -c1-12)"
[ -e "$stamp" ] && exit 0
command -v npm > /dev/null || { echo "npm-setup: no npm (scripts/install-deps installs it)" >&2; exit 1; }
mkdir -p "$dir"
[ -e "$dir/package.json" ] || echo '{"name": "hexsim-test-readers", "private": true}' > "$dir/package.json"
npm install --prefix "$dir" --no-audit --no-fund --silent "${pkgs[@]}" >&2
touch "$stamp"
