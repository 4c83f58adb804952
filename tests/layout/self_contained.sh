#!/usr/bin/env bash
# layout.self_contained: the repository must stand on its own.
#   1. Nothing cites a file outside it: neither the design documents the project started from
#      (their facts now live in docs/design.md and docs/middleware-notes.md) nor a path into the
#      folder beside the clone that held them.
#   2. The README stays a user's page: under 200 lines.
#   3. Every relative link of the README and of docs/**/*.md reaches a file or folder that exists.
#   4. Every section cited as "docs/design.md 4.6" (or docs/middleware-notes.md 5) is a heading
#      there ("## 4. ..." or "### 4.6 ...").
# Usage: self_contained.sh ROOT (a git work tree). Exit 0 when all hold, 1 listing what failed.
set -u
root=${1:?usage: self_contained.sh ROOT}
fail=0

# The pattern is assembled from pieces so that this script does not match it itself.
outside='\.\./sha''red'
spec='\bSP''EC\b'
design='DES''IGN\.md'
middleware='CYC''LONE\.md'
if hits=$(git -C "$root" grep -nE "$outside|$spec|$design|$middleware"); then
  echo "self_contained: citations of files outside the repository (cite docs/design.md or docs/middleware-notes.md):"
  echo "$hits"
  fail=1
fi

readme_lines=$(wc -l < "$root/README.md")
if (( readme_lines >= 200 )); then
  echo "self_contained: README.md has $readme_lines lines; a user's page stays under 200 (move the rest to docs/)"
  fail=1
fi

# Markdown links [text](target): skip URLs and in-page anchors, drop a #fragment, resolve the rest
# against the linking file's folder.
while IFS= read -r file; do
  dir=$(dirname "$root/$file")
  while IFS= read -r target; do
    case $target in http://* | https://* | mailto:* | '#'*) continue ;; esac
    path=${target%%#*}
    if [[ ! -e "$dir/$path" ]]; then
      echo "self_contained: $file links '$target', which does not exist"
      fail=1
    fi
  done < <(grep -oE '\]\([^) ]+\)' "$root/$file" | sed -E 's/^\]\((.*)\)$/\1/')
done < <(git -C "$root" ls-files -- README.md 'docs/*.md')

# Citations by section number: both ends of a range such as 1.2-1.3 must exist.
for doc in design middleware-notes; do
  while IFS= read -r number; do
    if ! grep -qE "^##+ ${number//./\\.}[. ]" "$root/docs/$doc.md"; then
      echo "self_contained: 'docs/$doc.md $number' is cited, but docs/$doc.md has no section $number"
      fail=1
    fi
  done < <(git -C "$root" grep -ohE "docs/$doc\.md\`? [0-9]+(\.[0-9]+)?(-[0-9]+(\.[0-9]+)?)?" |
           sed -E 's/^[^ ]+ //' | tr '-' '\n' | sort -u)
done

exit $fail
