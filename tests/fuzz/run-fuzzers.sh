#!/usr/bin/env bash
# Runs each fuzz target for a bounded time (make fuzz): usage run-fuzzers.sh BUILD_DIR SECONDS
# [TARGET...] (default: fuzz_gltf fuzz_exr). Each runs over its scratch corpus,
# BUILD_DIR/corpus-<target>, into which the committed seeds and regression inputs are copied
# first (the committed folders are never written); what it finds is kept there for the next
# run, merged down to the inputs that add coverage. Crashes go to BUILD_DIR/artifacts/<target>/,
# the full log to BUILD_DIR/logs/<target>.log. Prints each target's final statistics; exits
# 1 when any target found something.
set -uo pipefail

build=${1:?usage: run-fuzzers.sh BUILD_DIR SECONDS [TARGET...]}
seconds=${2:?usage: run-fuzzers.sh BUILD_DIR SECONDS [TARGET...]}
shift 2
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(fuzz_gltf fuzz_exr)
here=$(cd "$(dirname "$0")" && pwd)

# Per target: the committed corpus folder and libFuzzer's largest input. glTF text with data
# URIs needs room; an EXR header and a few chunks fit in far less.
declare -A corpus=([fuzz_gltf]=gltf [fuzz_exr]=exr)
declare -A max_len=([fuzz_gltf]=1048576 [fuzz_exr]=262144)

failed=()
summary=()
for t in "${targets[@]}"; do
  name=${corpus[$t]:-}
  if [ -z "$name" ]; then
    echo "run-fuzzers: unknown target $t (known: ${!corpus[*]})" >&2
    exit 2
  fi
  bin="$build/tests/fuzz/$t"
  [ -x "$bin" ] || { echo "run-fuzzers: $bin is not built (cmake --build --preset fuzz)" >&2; exit 2; }
  scratch="$build/corpus-$t"
  artifacts="$build/artifacts/$t"
  log="$build/logs/$t.log"
  mkdir -p "$scratch" "$artifacts" "$(dirname "$log")"
  # Seeds and regression inputs into the scratch corpus, never the other way.
  for src in "$here/corpus/$name" "$here/regressions/$name"; do
    [ -d "$src" ] && find "$src" -maxdepth 1 -type f -exec cp -f -t "$scratch" {} +
  done
  chmod -R u+w "$scratch"
  echo "== $t: ${seconds} s over $scratch ($(find "$scratch" -type f | wc -l) inputs), artifacts in $artifacts/"
  # -close_fd_mask=3: the loaders' warnings on stderr would flood the log; libFuzzer and the
  # sanitizers keep a stream of their own for their reports.
  "$bin" "$scratch" -max_total_time="$seconds" -max_len="${max_len[$t]}" -rss_limit_mb=2048 -timeout=10 \
    -dict="$here/$name.dict" -artifact_prefix="$artifacts/" -print_final_stats=1 -close_fd_mask=3 \
    >"$log" 2>&1
  rc=$?
  # Keep the scratch corpus to the inputs that still add coverage (libFuzzer writes every
  # new and reduced input as its own file, so it would only grow).
  if [ $rc -eq 0 ]; then
    rm -rf "$scratch.merged" && mkdir -p "$scratch.merged"
    if "$bin" -merge=1 -close_fd_mask=3 -rss_limit_mb=2048 -timeout=10 -max_len="${max_len[$t]}" \
         "$scratch.merged" "$scratch" >"$build/logs/$t.merge.log" 2>&1; then
      rm -rf "$scratch" && mv "$scratch.merged" "$scratch"
    else
      rm -rf "$scratch.merged"
    fi
  fi
  grep -aE '^#[0-9]+\s+(INITED|DONE)|^stat::|^(==[0-9]+==)?ERROR|^SUMMARY|^fuzz: |Test unit written|^artifact_prefix|Slowest unit' "$log"
  done_line=$(grep -aE '^#[0-9]+\s+DONE' "$log" | tail -1)
  if [ $rc -ne 0 ]; then
    failed+=("$t")
    summary+=("$t: FOUND SOMETHING (exit $rc): $(grep -a -m1 -E 'Test unit written' "$log" || echo "see $log")")
  else
    summary+=("$t: ${done_line:-no DONE line, see $log}")
  fi
done

echo "== fuzz summary (${seconds} s per target; logs in $build/logs/)"
printf '%s\n' "${summary[@]}"
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz: findings in ${failed[*]}: minimise with <target> -minimize_crash=1 -runs=10000 <artifact>," >&2
  echo "fuzz: commit as tests/fuzz/regressions/<gltf|exr>/<short-name> (tests/fuzz/README.md)" >&2
  exit 1
fi
