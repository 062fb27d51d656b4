#!/usr/bin/env bash
# Fault tests of the converter's command line (tools/curvify), one case a run:
#   cli_faults_test.sh CURVIFY RELIABILITY_TESTS CASE
# CASE: kill9 (kill -9 mid-write leaves the old file or the whole new one), unwritable (a
# read-only output folder), full_disk (a 1 MiB tmpfs), missing_input, batch_report (failures
# are recorded and the batch goes on), sigint and sigterm (a batch stops after the current
# file, removes temporary files, writes the report so far, exits 130/143), signal_twice (a
# second signal stops at once, keeps the old output of the file in progress, leaves no
# temporary file, also mid-write).
# RELIABILITY_TESTS is the curvify_reliability_tests binary: its CliSupport.FileReads test
# tells whether a file reads completely. Exit 0 pass, 1 fail, 77 skipped (reason printed).
set -uo pipefail

curvify=$1
checker=$2
case_name=$3
work=$(mktemp -d "${TMPDIR:-/tmp}/curvify-cli-faults.XXXXXX")
mounted=()
cleanup() {
  for m in "${mounted[@]}"; do umount "$m" 2>/dev/null; done
  rm -rf "$work"
}
trap cleanup EXIT

fail() { echo "FAIL: $*" >&2; exit 1; }
skip() { echo "SKIP: $*" >&2; exit 77; }
note() { echo "$*" >&2; }

# Whether FILE reads completely (a whole glTF/GLB).
reads() { CURVIFY_CHECK_FILE=$1 "$checker" --gtest_filter=CliSupport.FileReads >/dev/null 2>&1; }
# Whether the report FILE lists OK converted and FAILED failed files (one-line errors).
# CURVIFY_EXPECT_CANCELLED (environment) also checks the cancelled records.
report_has() {
  CURVIFY_CHECK_REPORT=$1 CURVIFY_EXPECT_OK=$2 CURVIFY_EXPECT_FAILED=$3 \
    "$checker" --gtest_filter=CliSupport.ReportCounts >"$work/report-check.log" 2>&1 ||
    { cat "$work/report-check.log" >&2; return 1; }
}

# An OBJ grid of N x N quads (2 N^2 triangles) with normals.
grid_obj() {
  awk -v n="$1" 'BEGIN {
    for (j = 0; j <= n; ++j) for (i = 0; i <= n; ++i) printf "v %.6f %.6f %.6f\n", i / n, j / n, 0.1 * sin(7 * i / n) * cos(5 * j / n);
    print "vn 0 0 1";
    for (j = 0; j < n; ++j) for (i = 0; i < n; ++i) {
      a = j * (n + 1) + i + 1; b = a + 1; c = a + n + 1; d = c + 1;
      printf "f %d//1 %d//1 %d//1\nf %d//1 %d//1 %d//1\n", a, b, d, a, d, c;
    }
  }' >"$2"
}

triangle_obj() { printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n' >"$1"; }

# Seconds since the epoch, with fractions, and their difference.
now() { date +%s.%N; }
minus() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.3f", a - b }'; }

# Any temporary file the atomic writer may have left in FOLDER (".NAME.tmpPID.N").
temporaries() { find "$1" -name '.*.tmp*' 2>/dev/null; }

# Waits (up to 60 s) until the command "$2..." succeeds while process $1 runs; fails if the
# process ends first.
wait_while_running_until() {
  local pid=$1
  shift
  for _ in $(seq 1 6000); do
    "$@" && break
    kill -0 "$pid" 2>/dev/null || break
    sleep 0.01
  done
  kill -0 "$pid" 2>/dev/null || fail "the batch ended before it could be interrupted: $(cat "$work/stderr")"
}

# Waits up to $2 tenths of a second for process $1 to end; kills it and fails with $3 if not.
wait_for_exit() {
  local pid=$1 tenths=$2 waited=0
  while kill -0 "$pid" 2>/dev/null && [ "$waited" -lt "$tenths" ]; do sleep 0.1; waited=$((waited + 1)); done
  if kill -0 "$pid" 2>/dev/null; then
    kill -9 "$pid"
    fail "$3"
  fi
}

# Mounts a tmpfs with OPTIONS at DIR; false when not permitted (not root, no CAP_SYS_ADMIN).
mount_tmpfs() {
  mkdir -p "$2"
  mount -t tmpfs -o "$1" tmpfs "$2" 2>/dev/null || return 1
  mounted+=("$2")
}

case "$case_name" in

kill9)
  # The output exists (an old conversion); a big conversion into it is killed with SIGKILL,
  # once while its temporary file is being written, then at random moments. The target must
  # be the old file or the whole new one every time.
  grid_obj 350 "$work/big.obj"
  triangle_obj "$work/small.obj"
  mkdir -p "$work/out"
  "$curvify" -q --refine none "$work/small.obj" -o "$work/out/scene.glb" || fail "the first conversion failed"
  old_sum=$(sha256sum <"$work/out/scene.glb")
  start=$(now)
  "$curvify" -q --refine none "$work/big.obj" -o "$work/full.glb" || fail "the big conversion failed"
  full=$(minus "$(now)" "$start")
  note "a whole conversion takes $full s"
  old=0 new=0 mid_write=0
  for round in $(seq 1 12); do
    if [ "$round" -eq 1 ] || [ "$round" -eq 2 ]; then
      # Wait for the temporary file, then kill at once: certainly mid-write.
      "$curvify" -q --refine none "$work/big.obj" -o "$work/out/scene.glb" &
      pid=$!
      while kill -0 "$pid" 2>/dev/null && [ -z "$(temporaries "$work/out")" ]; do :; done
      [ -n "$(temporaries "$work/out")" ] && mid_write=$((mid_write + 1))
    else
      delay=$(awk -v f="$full" -v r="$RANDOM" 'BEGIN { printf "%.3f", f * r / 32767 }')
      "$curvify" -q --refine none "$work/big.obj" -o "$work/out/scene.glb" &
      pid=$!
      sleep "$delay"
    fi
    kill -9 "$pid" 2>/dev/null
    wait "$pid" 2>/dev/null
    [ -e "$work/out/scene.glb" ] || fail "round $round: the output is gone (neither old nor new)"
    if [ "$(sha256sum <"$work/out/scene.glb")" = "$old_sum" ]; then
      old=$((old + 1))
    elif reads "$work/out/scene.glb" && cmp -s "$work/out/scene.glb" "$work/full.glb"; then
      new=$((new + 1))
      # Put the old file back for the next round.
      "$curvify" -q --refine none "$work/small.obj" -o "$work/out/scene.glb" || fail "restoring the old output failed"
    else
      fail "round $round: the output is a partial or foreign file ($(stat -c %s "$work/out/scene.glb") bytes)"
    fi
    rm -f "$work"/out/.*.tmp*  # what SIGKILL left behind (it cannot be cleaned up)
  done
  [ "$mid_write" -ge 1 ] || note "warning: no kill landed while the temporary file existed"
  echo "kill9: 12 kills ($mid_write certainly mid-write): $old left the old file, $new the whole new one"
  ;;

unwritable)
  triangle_obj "$work/in.obj"
  if [ "$(id -u)" -eq 0 ]; then
    # Permissions do not stop root: a read-only file system does.
    mount_tmpfs ro,size=1m "$work/ro" || skip "cannot mount a read-only tmpfs (needs root with CAP_SYS_ADMIN)"
  else
    mkdir -p "$work/ro" && chmod 555 "$work/ro"
  fi
  err=$("$curvify" -q "$work/in.obj" -o "$work/ro/out.glb" 2>&1)
  code=$?
  [ "$code" -ne 0 ] || fail "writing into a read-only folder succeeded"
  [ "$(printf '%s\n' "$err" | wc -l)" -eq 1 ] || fail "not one line: $err"
  case "$err" in *"$work/ro/out.glb"*) ;; *) fail "the error does not name the output: $err" ;; esac
  [ -z "$(ls -A "$work/ro")" ] || fail "something was left in the read-only folder"
  # An output folder below a regular file.
  touch "$work/plain"
  err=$("$curvify" -q "$work/in.obj" -o "$work/plain/out.glb" 2>&1)
  code=$?
  [ "$code" -ne 0 ] || fail "writing below a regular file succeeded"
  [ "$(printf '%s\n' "$err" | wc -l)" -eq 1 ] || fail "not one line: $err"
  echo "unwritable: exit $code, '$err'"
  ;;

full_disk)
  mount_tmpfs size=1m "$work/small" || skip "cannot mount a 1 MiB tmpfs (needs root with CAP_SYS_ADMIN)"
  grid_obj 250 "$work/big.obj"  # a ~5 MB output
  triangle_obj "$work/small.obj"
  "$curvify" -q --refine none "$work/small.obj" -o "$work/small/scene.glb" || fail "a small conversion into the tmpfs failed"
  old_sum=$(sha256sum <"$work/small/scene.glb")
  err=$("$curvify" -q --refine none "$work/big.obj" -o "$work/small/scene.glb" 2>&1)
  code=$?
  [ "$code" -eq 3 ] || fail "a full disk gave exit code $code, not 3: $err"
  [ "$(printf '%s\n' "$err" | wc -l)" -eq 1 ] || fail "not one line: $err"
  case "$err" in *"No space left"*) ;; *) fail "the error does not say the disk is full: $err" ;; esac
  [ "$(sha256sum <"$work/small/scene.glb")" = "$old_sum" ] || fail "the old output was changed"
  [ -z "$(temporaries "$work/small")" ] || fail "a temporary file was left: $(temporaries "$work/small")"
  # A .gltf (several files) and the report on the full disk.
  err=$("$curvify" -q --refine none "$work/big.obj" -o "$work/small/scene.gltf" --report "$work/small/report.json" 2>&1)
  code=$?
  [ "$code" -ne 0 ] || fail "a .gltf onto a full disk succeeded"
  [ -z "$(temporaries "$work/small")" ] || fail "a temporary file was left: $(temporaries "$work/small")"
  [ ! -e "$work/small/scene.gltf" ] || reads "$work/small/scene.gltf" || fail "a partial scene.gltf was left"
  echo "full_disk: exit 3, '$err'"
  ;;

missing_input)
  err=$("$curvify" -q "$work/nothing.obj" -o "$work/out.glb" 2>&1)
  code=$?
  [ "$code" -eq 3 ] || fail "a missing input gave exit code $code, not 3: $err"
  [ "$(printf '%s\n' "$err" | wc -l)" -eq 1 ] || fail "not one line: $err"
  case "$err" in *nothing.obj*"not found"*) ;; *) fail "the error does not name the file: $err" ;; esac
  [ ! -e "$work/out.glb" ] || fail "an output was written"
  : >"$work/empty.gltf"
  err=$("$curvify" -q "$work/empty.gltf" -o "$work/out.glb" 2>&1)
  code=$?
  [ "$code" -eq 3 ] || fail "an empty input gave exit code $code, not 3: $err"
  case "$err" in *empty.gltf*"empty"*) ;; *) fail "the error does not say the file is empty: $err" ;; esac
  mkdir -p "$work/folder.glb"
  err=$("$curvify" -q "$work/folder.glb" -o "$work/outdir" 2>&1)
  code=$?
  [ "$code" -ne 0 ] || fail "a folder named like a file, without files, gave exit code 0"
  echo "missing_input: exit 3, '$(printf '%s' "$err" | head -1)'"
  ;;

batch_report)
  mkdir -p "$work/in"
  triangle_obj "$work/in/a-good.obj"
  : >"$work/in/b-empty.gltf"
  printf '{"asset": {"version": "2.0"}, "nodes": [' >"$work/in/c-broken.gltf"
  printf 'v 0 0 0\nf 1 2 3\n' >"$work/in/d-bad-index.obj"
  triangle_obj "$work/in/e-good.obj"
  err=$("$curvify" -q -j 1 "$work/in" "$work/missing.obj" -o "$work/out" --report "$work/report.json" 2>&1)
  code=$?
  [ "$code" -eq 2 ] || fail "a batch with failures gave exit code $code, not 2: $err"
  [ -f "$work/report.json" ] || fail "no report"
  report_has "$work/report.json" 2 4 || fail "the report is wrong"
  for name in a-good e-good; do reads "$work/out/in/$name.glb" || reads "$work/out/$name.glb" || fail "$name.glb was not written whole"; done
  [ -z "$(temporaries "$work/out")" ] || fail "temporary files were left"
  echo "batch_report: exit 2, 2 ok and 4 failures recorded"
  ;;

sigint | sigterm | sighup)
  # A 6-file batch, one file at a time; CURVIFY_TEST_DELAY_MS (a hook for these tests) makes
  # each file pause 1.5 s between converting and writing, so the signal finds one in progress.
  signal=${case_name#sig}
  signal=${signal^^}
  expected_code=$((128 + $(kill -l "$signal")))
  mkdir -p "$work/in"
  for k in 1 2 3 4 5 6; do grid_obj 40 "$work/in/scene$k.obj"; done
  # Job control on: a background job of a non-interactive shell would ignore SIGINT.
  set -m
  CURVIFY_TEST_DELAY_MS=1500 "$curvify" -q -j 1 --refine none "$work/in" -o "$work/out" \
    --report "$work/report.json" 2>"$work/stderr" &
  pid=$!
  set +m
  outputs() { find "$work/out" -name '*.glb' 2>/dev/null | wc -l; }
  # Signal once the first file is written (the second is then in progress).
  one_written() { [ "$(outputs)" -ge 1 ]; }
  wait_while_running_until "$pid" one_written
  kill -s "$signal" "$pid"
  done_at_signal=$(outputs)  # counted after the signal: every file finished before it
  wait_for_exit "$pid" 600 "the batch did not stop within 60 s of SIG$signal"
  wait "$pid"
  code=$?
  converted=$(outputs)
  [ "$code" -ne 0 ] || fail "an interrupted batch exited 0"
  [ "$code" -eq "$expected_code" ] || fail "SIG$signal gave exit code $code, not $expected_code: $(cat "$work/stderr")"
  [ "$converted" -le $((done_at_signal + 1)) ] ||
    fail "the batch did not stop after the file in progress: $done_at_signal files were written when SIG$signal came, $converted in the end"
  [ "$converted" -lt 6 ] || fail "the batch did not stop: all 6 files were converted"
  [ -f "$work/report.json" ] || fail "no report after SIG$signal"
  [ -z "$(temporaries "$work")" ] || fail "temporary files were left: $(temporaries "$work")"
  for f in $(find "$work/out" -name '*.glb'); do reads "$f" || fail "$f is not whole"; done
  CURVIFY_EXPECT_CANCELLED=$((6 - converted)) report_has "$work/report.json" "$converted" 0 ||
    fail "the report does not list the converted files and the cancelled ones"
  # In input order: the converted files, then the cancelled ones.
  statuses=$(grep -o '"status": "[a-z]*"' "$work/report.json" | cut -d'"' -f4 | tr '\n' ' ')
  wanted=$(for k in 1 2 3 4 5 6; do [ "$k" -le "$converted" ] && printf 'ok ' || printf 'cancelled '; done)
  [ "$statuses" = "$wanted" ] || fail "report statuses '$statuses', wanted '$wanted'"
  grep -q "\"interrupted\": \"SIG$signal\"" "$work/report.json" || fail "the report does not say it was interrupted"
  grep -q "interrupted by SIG$signal: $converted of 6 files converted" "$work/stderr" ||
    fail "no line saying the batch was interrupted: $(cat "$work/stderr")"
  echo "sig$signal: stopped with exit $code after $converted of 6 files ($done_at_signal written when the signal came)"
  ;;

signal_twice)
  # A second signal stops at once: the file in progress is not written (its old output stays),
  # the report says so, no temporary file is left. First while a file pauses before writing
  # (CURVIFY_TEST_DELAY_MS, as above), then while a big file is being written.
  mkdir -p "$work/in" "$work/out"
  for k in 1 2 3; do grid_obj 40 "$work/in/scene$k.obj"; done
  triangle_obj "$work/small.obj"
  "$curvify" -q --refine none "$work/small.obj" -o "$work/out/scene2.glb" || fail "the first conversion failed"
  old_sum=$(sha256sum <"$work/out/scene2.glb")
  set -m
  CURVIFY_TEST_DELAY_MS=3000 "$curvify" -q -j 1 --refine none "$work/in" -o "$work/out" \
    --report "$work/report.json" 2>"$work/stderr" &
  pid=$!
  set +m
  # Both signals while scene2 pauses before writing (the tool says when it pauses; a signal
  # between two files would stop the batch before the second one came).
  wait_while_running_until "$pid" grep -q "before writing .*scene2.glb" "$work/stderr"
  kill -s INT "$pid"
  sleep 0.3
  kill -s INT "$pid"
  wait_for_exit "$pid" 100 "the batch did not stop at once on a second SIGINT"
  wait "$pid"
  code=$?
  [ "$code" -eq 130 ] || fail "two SIGINTs gave exit code $code, not 130: $(cat "$work/stderr")"
  [ "$(sha256sum <"$work/out/scene2.glb")" = "$old_sum" ] || fail "the output of the file in progress was replaced"
  [ ! -e "$work/out/scene3.glb" ] || fail "a file was converted after the signals"
  [ -z "$(temporaries "$work")" ] || fail "temporary files were left: $(temporaries "$work")"
  CURVIFY_EXPECT_CANCELLED=2 report_has "$work/report.json" 1 0 || fail "the report is wrong"
  grep -q "scene2.obj: interrupted while converting (SIGINT)" "$work/report.json" ||
    fail "the report does not say that scene2 was interrupted"
  grep -q "SIGINT again: stopped at once" "$work/stderr" || fail "no line saying it stopped at once: $(cat "$work/stderr")"
  # While a big file is being written: SIGTERM twice once its temporary file exists. The
  # target must be the old file or the whole new one, and no temporary file may remain.
  grid_obj 350 "$work/big.obj"
  "$curvify" -q --refine none "$work/big.obj" -o "$work/full.glb" || fail "the big conversion failed"
  aborted=0 finished=0
  for round in 1 2 3; do
    "$curvify" -q --refine none "$work/small.obj" -o "$work/out/big.glb" || fail "restoring the old output failed"
    old_sum=$(sha256sum <"$work/out/big.glb")
    "$curvify" -q --refine none "$work/big.obj" -o "$work/out/big.glb" 2>"$work/stderr" &
    pid=$!
    while kill -0 "$pid" 2>/dev/null && [ -z "$(temporaries "$work/out")" ]; do :; done
    kill -s TERM "$pid" 2>/dev/null
    sleep 0.01
    kill -s TERM "$pid" 2>/dev/null
    wait "$pid"
    code=$?
    [ "$code" -eq 143 ] || [ "$code" -eq 0 ] || fail "round $round: exit code $code, not 143: $(cat "$work/stderr")"
    [ -z "$(temporaries "$work/out")" ] || fail "round $round: temporary files were left: $(temporaries "$work/out")"
    if [ "$(sha256sum <"$work/out/big.glb")" = "$old_sum" ]; then
      aborted=$((aborted + 1))  # stopped mid-write: its temporary file was removed
    elif cmp -s "$work/out/big.glb" "$work/full.glb"; then
      finished=$((finished + 1))
    else
      fail "round $round: the output is a partial or foreign file ($(stat -c %s "$work/out/big.glb") bytes)"
    fi
  done
  [ "$aborted" -ge 1 ] || note "warning: no second signal landed while the temporary file existed"
  echo "signal_twice: exit 130 with the old output kept; mid-write: $aborted stopped at once, $finished finished the file"
  ;;

*)
  echo "cli_faults_test.sh: unknown case '$case_name'" >&2
  exit 1
  ;;
esac
