#!/usr/bin/env bash
# Every program's --help and --version: exit 0, the text on standard output, nothing on
# standard error; a subcommand's --help too; a bad flag still exits 2.
#   help_version_test.sh <program> <name> <scratch dir> [subcommand ...]
set -u
bin=$1; name=$2; dir=$3/help-version-$name; shift 3
rm -rf "$dir"; mkdir -p "$dir"
out=$dir/stdout; err=$dir/stderr
fail() { echo "FAIL ($name): $*"; echo "--- stdout"; cat "$out"; echo "--- stderr"; cat "$err"; exit 1; }
check_ok() { # <what> <text stdout must contain>
  [ "$rc" -eq 0 ] || fail "$1: exit $rc, expected 0"
  [ ! -s "$err" ] || fail "$1: printed on standard error"
  grep -qF -- "$2" "$out" || fail "$1: standard output lacks '$2'"
  echo "ok: $1"
}
"$bin" --help >"$out" 2>"$err"; rc=$?; check_ok "--help" "usage"
"$bin" --version >"$out" 2>"$err"; rc=$?; check_ok "--version" "$name "
grep -q "^$name [0-9]*\.[0-9]*\.[0-9]*$" "$out" || fail "--version: no '$name MAJOR.MINOR.PATCH' line"
grep -q '^device: .*Vulkan' "$out" && grep -q '^driver: ' "$out" || fail "--version: no device and driver lines"
cat "$out"
for sub in "$@"; do
  "$bin" "$sub" --help >"$out" 2>"$err"; rc=$?; check_ok "$sub --help" "$name $sub"
done
"$bin" --no-such-flag >"$out" 2>"$err"; rc=$?
[ $rc -eq 2 ] || fail "a bad flag: exit $rc, expected 2"
echo "ok: a bad flag exits 2"
