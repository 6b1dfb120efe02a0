#!/usr/bin/env bash
# Moves policy exports off main onto the branch `results` (docs/results/EXPORTS.md), the way
# deploy/campaign/fetch_exports.sh brings them back: for each PATH (a policy.bin under docs/results, or a
# run folder holding one) it adds the file to the branch at the same path (a new commit on the
# branch, made with a temporary index, so nothing is checked out), lists its sha256 in
# docs/results/EXPORTS.sha256, ignores it in docs/results/.gitignore and removes it from main's
# index (git rm --cached; the file stays in the working tree). Commit main afterwards, and push
# both: git push origin main results. Idempotent: an export already listed with the same sha256
# is only untracked; one listed with another is refused.
# Usage: deploy/campaign/archive_exports.sh [--remove] PATH...
#   --remove     also delete the files from the working tree once they are on the branch (by
#                default they stay, ignored; deploy/campaign/fetch_exports.sh restores them either way)
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/../lib.sh"
LIST="docs/results/EXPORTS.sha256" IGNORE="docs/results/.gitignore" BRANCH="results"
REMOVE=0 PATHS=()
die() { echo "archive_exports.sh: $*" >&2; exit 2; }
while [ $# -gt 0 ]; do
  case "$1" in
    --remove) REMOVE=1; shift ;;
    -h|--help) sed -n '2,13p' "$0"; exit 0 ;;
    -*) die "unknown argument '$1' (see --help)" ;;
    *) PATHS+=("$1"); shift ;;
  esac
done
[ ${#PATHS[@]} -gt 0 ] || die "give the exports or run folders to move (see --help)"
cd "$ROOT"
git rev-parse --verify -q "refs/heads/$BRANCH" > /dev/null \
  || die "no local branch $BRANCH: run deploy/campaign/fetch_exports.sh first (it fetches it)"
files=()
for p in "${PATHS[@]}"; do
  case "$p" in /*) p="${p#"$ROOT"/}" ;; esac
  p="${p#./}" p="${p%/}"
  [ -d "$p" ] && p="$p/policy.bin"
  [ -f "$p" ] || die "$p: no such export"
  case "$p" in docs/results/*) ;; *) die "$p is not under docs/results" ;; esac
  files+=("$p")
done
tmp_index="$(mktemp)"
trap 'rm -f "$tmp_index"' EXIT
rm -f "$tmp_index"
GIT_INDEX_FILE="$tmp_index" git read-tree "$BRANCH"
added=0
for f in "${files[@]}"; do
  sum="$(sha256sum "$f" | cut -d' ' -f1)"
  listed="$(awk -v p="$f" '$2 == p || $2 == "*" p { print $1 }' "$LIST")"
  if [ -n "$listed" ] && [ "$listed" != "$sum" ]; then
    die "$f is listed in $LIST with another sha256 ($listed): not moved"
  fi
  if [ -z "$listed" ]; then
    blob="$(git hash-object -w "$f")"
    GIT_INDEX_FILE="$tmp_index" git update-index --add --cacheinfo 100644 "$blob" "$f"
    echo "$sum  $f" >> "$LIST"
    added=$((added + 1))
  fi
  rel="/${f#docs/results/}"
  grep -qxF "$rel" "$IGNORE" || echo "$rel" >> "$IGNORE"
  git rm -q --cached --ignore-unmatch "$f"
  [ "$REMOVE" -eq 0 ] || rm -f "$f"
done
if [ "$added" -gt 0 ]; then
  # The branch's own copy of the list, so that a clone of the branch alone can check its files.
  GIT_INDEX_FILE="$tmp_index" git update-index --add --cacheinfo 100644 \
    "$(git hash-object -w "$LIST")" "$LIST"
  tree="$(GIT_INDEX_FILE="$tmp_index" git write-tree)"
  commit="$(git commit-tree "$tree" -p "$BRANCH" -m "results: $added export(s) from main")"
  git update-ref "refs/heads/$BRANCH" "$commit"
fi
git add "$LIST" "$IGNORE"
echo "archive_exports.sh: ${#files[@]} export(s) off main ($added new on $BRANCH); commit main, then git push origin main $BRANCH" >&2
