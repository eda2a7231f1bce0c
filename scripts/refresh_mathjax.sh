#!/usr/bin/env bash
# Re-fetch the local copy of MathJax 3 that the book serves (no CDN: the book must render math
# offline). Keeps only the subset the book needs: the combined TeX/MathML -> CommonHTML
# component, its TeX extensions, the woff-v2 fonts and the licence.
#
# Usage: scripts/refresh_mathjax.sh [version]   (needs npm; default version 3.2.2)
set -euo pipefail
version="${1:-3.2.2}"
root="$(cd "$(dirname "$0")/.." && pwd)"
dest="$root/book/_extra/mathjax"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

(cd "$work" && npm pack --silent "mathjax@$version" >/dev/null && tar xzf "mathjax-$version.tgz")
src="$work/package"

rm -rf "$dest"
mkdir -p "$dest/output/chtml/fonts" "$dest/input/tex"
cp "$src/LICENSE" "$dest/LICENSE"
cp "$src/es5/tex-mml-chtml.js" "$dest/tex-mml-chtml.js"
cp -r "$src/es5/output/chtml/fonts/woff-v2" "$dest/output/chtml/fonts/woff-v2"
cp -r "$src/es5/input/tex/extensions" "$dest/input/tex/extensions"
printf 'MathJax %s (npm package mathjax@%s, subset: es5/tex-mml-chtml.js, es5/input/tex/extensions,\nes5/output/chtml/fonts/woff-v2), licensed under the Apache License 2.0 (see LICENSE).\nRefresh with scripts/refresh_mathjax.sh.\n' \
    "$version" "$version" >"$dest/VERSION"
echo "MathJax $version copied to ${dest#"$root"/} ($(du -sh "$dest" | cut -f1))"
