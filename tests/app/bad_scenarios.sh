#!/bin/sh
# Every malformed scenario in tests/app/bad/ must give exit status 2, exactly one
# line on stderr that names the expected key path (the file's "# expect:" line)
# and a file:line, no output file, and finish within 20 s (no hang, no crash).
# usage: bad_scenarios.sh NAVMC_BINARY BAD_DIR
set -u
NAVMC="$1"
DIR="$2"
WORK="$(mktemp -d)"
trap 'rm -rf "$WORK"' EXIT
fail=0
count=0
for f in "$DIR"/*.yaml; do
  count=$((count + 1))
  name="$(basename "$f" .yaml)"
  expect="$(sed -n 's/^# expect: //p' "$f" | head -n 1)"
  # An empty pattern would match every message (issue 38): a file must say what it expects.
  if [ -z "$expect" ]; then
    echo "FAIL $name: no '# expect: ' line (or an empty one) in $f"; fail=1; continue
  fi
  out="$WORK/$name.h5"
  timeout 20 "$NAVMC" run "$f" -o "$out" --quiet >"$WORK/stdout" 2>"$WORK/stderr"
  rc=$?
  lines="$(wc -l <"$WORK/stderr")"
  msg="$(cat "$WORK/stderr")"
  if [ "$rc" -ne 2 ]; then
    echo "FAIL $name: exit status $rc, expected 2: $msg"; fail=1; rm -f "$WORK"/*.h5*; continue
  fi
  if [ "$lines" -ne 1 ]; then
    echo "FAIL $name: $lines lines on stderr, expected 1:"; cat "$WORK/stderr"; fail=1; continue
  fi
  case "$msg" in
    *"$expect"*) ;;
    *) echo "FAIL $name: message does not name '$expect': $msg"; fail=1; continue ;;
  esac
  if ! printf '%s' "$msg" | grep -Eq '[A-Za-z0-9_./-]+:[0-9]+'; then
    echo "FAIL $name: message has no file:line: $msg"; fail=1; continue
  fi
  if [ -n "$(ls -A "$WORK" | grep -v -e '^stdout$' -e '^stderr$')" ]; then
    echo "FAIL $name: left files behind: $(ls "$WORK")"; fail=1
    find "$WORK" -name '*.h5*' -delete
    continue
  fi
  echo "ok   $name: $msg"
done
# An unwritable output path: a directory that is a regular file.
touch "$WORK/not_a_dir"
timeout 20 "$NAVMC" run "$DIR/../../../scenarios/default.yaml" -o "$WORK/not_a_dir/out.h5" --quiet \
  >"$WORK/stdout" 2>"$WORK/stderr"
rc=$?
if [ "$rc" -ne 2 ] || [ "$(wc -l <"$WORK/stderr")" -ne 1 ]; then
  echo "FAIL unwritable output: exit $rc: $(cat "$WORK/stderr")"; fail=1
else
  echo "ok   unwritable output: $(cat "$WORK/stderr")"
fi
echo "$count malformed scenarios checked"
[ "$count" -ge 40 ] || { echo "FAIL: fewer than 40 malformed scenarios"; fail=1; }
exit $fail
