#!/usr/bin/env bash
# Dangling references in the repository: every docs/<name>.md (or .sh) named in a source, test or
# documentation file exists, and every relative Markdown link [text](path) in a .md file
# resolves (from that file's folder; #anchors and web addresses not checked). Prints each
# dangling one as FILE:LINE: TARGET and exits 1 if there is any.
set -uo pipefail
cd "${1:-$(dirname "$0")/../..}"
if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  files() { git ls-files -- "$@"; }
else
  files() { find . -type f \( -name '*.md' -o -name '*.cpp' -o -name '*.hpp' -o -name '*.js' -o -name '*.mjs' -o -name '*.sh' -o -name '*.txt' -o -name '*.yaml' \) -not -path './build*' | sed 's#^\./##'; }
fi
bad=0
# 1. docs/<name>.md named anywhere
# (a path that merely ends in docs/…, such as tests/docs/check_links.sh, is not one)
while IFS=: read -r file line ref; do
  ref=${ref#"${ref%%docs/*}"}
  [ -e "$ref" ] || { echo "$file:$line: $ref (no such file)"; bad=1; }
done < <(files '*.md' '*.cpp' '*.hpp' '*.js' '*.mjs' '*.sh' '*.txt' '*.yaml' '.ci/run' |
         xargs grep -noE '(^|[^A-Za-z0-9_./-])docs/[A-Za-z0-9_-]+\.(md|sh)' 2>/dev/null)
# 2. relative Markdown links
while IFS= read -r md; do
  dir=$(dirname "$md")
  while IFS=: read -r line link; do
    target=${link#*](}; target=${target%)}; target=${target%%#*}; target=${target%% *}
    case "$target" in ''|http:*|https:*|mailto:*) continue ;; esac
    [ -e "$dir/$target" ] || { echo "$md:$line: $target (link does not resolve)"; bad=1; }
  done < <(grep -noE '\]\([^)]+\)' "$md")
done < <(files '*.md')
[ $bad -eq 0 ] && echo "no dangling reference"
exit $bad
