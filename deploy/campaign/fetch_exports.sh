#!/usr/bin/env bash
# Puts the policy exports (policy.bin) that main does not keep back into docs/results, from the
# branch `results` of this repository (docs/results/EXPORTS.md): every file listed in
# docs/results/EXPORTS.sha256, at its path, checked against its sha256. The branch is read with
# git cat-file, never checked out; it is the local branch `results` when that has the files, else
# origin's (its remote-tracking ref, or `git fetch origin results:results`). Idempotent: a file
# that is there and matches is left alone; a file that is there and differs is reported and left
# alone (move it away to restore the listed one); nothing else in the tree is touched.
# The restored files are git-ignored (docs/results/.gitignore), so they do not show as untracked.
# Usage: deploy/campaign/fetch_exports.sh [--quiet] [PATH ...]
#   PATH: only the exports under these paths, from the repository root (a run folder,
#         docs/results/runs, ...); default all.
#   EXPORTS_REMOTE=NAME: fetch from that remote instead of origin.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/../lib.sh"
LIST_REL="docs/results/EXPORTS.sha256" BRANCH="results" REMOTE="${EXPORTS_REMOTE:-origin}"
QUIET=0 FILTERS=()
say() { [ "$QUIET" -eq 1 ] || echo "fetch_exports.sh: $*" >&2; }
die() { echo "fetch_exports.sh: $*" >&2; exit 2; }
while [ $# -gt 0 ]; do
  case "$1" in
    -q|--quiet) QUIET=1; shift ;;
    -h|--help) sed -n '2,13p' "$0"; exit 0 ;;
    -*) die "unknown argument '$1' (see --help)" ;;
    *) FILTERS+=("$1"); shift ;;
  esac
done
cd "$ROOT"
git rev-parse --git-dir > /dev/null 2>&1 || die "$ROOT is not a git clone"
[ -f "$LIST_REL" ] || die "$LIST_REL is missing"
if command -v sha256sum > /dev/null; then sha256() { sha256sum | cut -d' ' -f1; }
else sha256() { shasum -a 256 | cut -d' ' -f1; }; fi

# The entries wanted: "SUM PATH" lines of the list, under the filters when there are some.
wanted=()
while read -r sum path; do
  [ -n "$sum" ] || continue
  path="${path#\*}"  # sha256sum's binary-mode marker
  if [ ${#FILTERS[@]} -gt 0 ]; then
    hit=0
    for f in "${FILTERS[@]}"; do
      case "$f" in /*) f="${f#"$ROOT"/}" ;; esac
      f="${f#./}" f="${f%/}"
      case "$path" in "$f"|"$f"/*) hit=1 ;; esac
    done
    [ "$hit" -eq 1 ] || continue
  fi
  wanted+=("$sum $path")
done < "$LIST_REL"
[ ${#wanted[@]} -gt 0 ] || die "no export of $LIST_REL is under ${FILTERS[*]}"

# What is missing or wrong in the working tree.
todo=() present=0 differ=0
for e in "${wanted[@]}"; do
  sum="${e%% *}" path="${e#* }"
  if [ -f "$path" ]; then
    if [ "$(sha256 < "$path")" = "$sum" ]; then present=$((present + 1)); continue; fi
    echo "fetch_exports.sh: $path differs from $LIST_REL; left as it is" >&2
    differ=$((differ + 1))
    continue
  fi
  todo+=("$e")
done

# A ref of the branch that has every missing file: the local branch, origin's remote-tracking
# ref, else the branch fetched from origin into the local one.
has_all() {
  local e
  git rev-parse -q --verify "$1^{commit}" > /dev/null || return 1
  for e in "${todo[@]}"; do git cat-file -e "$1:${e#* }" 2> /dev/null || return 1; done
}
ref=""
if [ ${#todo[@]} -gt 0 ]; then
  for r in "refs/heads/$BRANCH" "refs/remotes/$REMOTE/$BRANCH"; do
    if has_all "$r"; then ref="$r"; break; fi
  done
  if [ -z "$ref" ]; then
    say "fetching the branch $BRANCH from $REMOTE"
    git fetch --quiet "$REMOTE" "$BRANCH:$BRANCH" \
      || die "could not fetch the branch $BRANCH from $REMOTE ($(git remote get-url "$REMOTE" 2> /dev/null || echo 'no such remote'))"
    has_all "refs/heads/$BRANCH" || die "the branch $BRANCH lacks exports that $LIST_REL lists"
    ref="refs/heads/$BRANCH"
  fi
fi

restored=0 bad=0
for e in "${todo[@]}"; do
  sum="${e%% *}" path="${e#* }"
  mkdir -p "$(dirname "$path")"
  tmp="$path.fetching.$$"
  git cat-file blob "$ref:$path" > "$tmp"
  if [ "$(sha256 < "$tmp")" != "$sum" ]; then
    rm -f "$tmp"
    echo "fetch_exports.sh: $path on $ref does not match $LIST_REL; not restored" >&2
    bad=$((bad + 1))
    continue
  fi
  mv "$tmp" "$path"
  restored=$((restored + 1))
done
say "${#wanted[@]} exports: $restored restored${ref:+ from $ref}, $present already there and verified$([ "$differ" -eq 0 ] || echo ", $differ differ")$([ "$bad" -eq 0 ] || echo ", $bad bad on the branch")"
[ "$differ" -eq 0 ] && [ "$bad" -eq 0 ]
