#!/usr/bin/env bash
# cmake/revision.cmake: the version carries the git revision of a checkout (".dirty" when a
# tracked file differs from the commit), the bare version outside one, and the file is rewritten
# only when its text changes.
# usage: revision.sh CMAKE SCRIPT WORKDIR
set -u
cmake=$1 script=$(realpath "$2") work=$3
rm -rf "$work" && mkdir -p "$work/repo" "$work/plain"
fail() { echo "FAIL: $*"; exit 1; }
# WORKDIR may lie inside the project's own checkout: git must not look above it
export GIT_CEILING_DIRECTORIES=$work
gen() { "$cmake" -DSRC="$1" -DOUT="$2" -DVERSION=1.2.3 -P "$script" || fail "cmake -P in $1"; }
version_in() { sed -n 's/.*const char\* const version = "\(.*\)";/\1/p' "$1"; }
gen "$work/plain" "$work/plain.cpp"
[ "$(version_in "$work/plain.cpp")" = "1.2.3" ] || fail "outside a checkout: $(cat "$work/plain.cpp")"
if ! command -v git > /dev/null; then
  echo "git is not installed: only the plain version is checked"
  echo PASS
  exit 0
fi
cd "$work/repo" || fail "cd"
git init -q . && git config user.email t@example.org && git config user.name t
echo a > file && git add file && git commit -qm one || fail "git commit"
rev=$(git rev-parse --short=7 HEAD)
gen "$work/repo" "$work/clean.cpp"
[ "$(version_in "$work/clean.cpp")" = "1.2.3+g$rev" ] || fail "clean: $(cat "$work/clean.cpp")"
touch -d '2000-01-01' "$work/clean.cpp"
gen "$work/repo" "$work/clean.cpp"
[ "$(stat -c %Y "$work/clean.cpp")" = "$(date -d '2000-01-01' +%s)" ] ||
  fail "the same text was written again (everything that depends on it would rebuild)"
touch file  # touched, not changed: still clean
gen "$work/repo" "$work/clean.cpp"
[ "$(version_in "$work/clean.cpp")" = "1.2.3+g$rev" ] || fail "touched: $(cat "$work/clean.cpp")"
echo b > file
gen "$work/repo" "$work/clean.cpp"
[ "$(version_in "$work/clean.cpp")" = "1.2.3+g$rev.dirty" ] || fail "dirty: $(cat "$work/clean.cpp")"
# a folder inside a checkout that is not itself the checkout's top: the plain version
mkdir -p "$work/repo/sub"
gen "$work/repo/sub" "$work/sub.cpp"
[ "$(version_in "$work/sub.cpp")" = "1.2.3" ] || fail "inside another checkout: $(cat "$work/sub.cpp")"
echo PASS
