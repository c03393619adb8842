#!/bin/sh
# Every fuzz regression (tests/fuzz/regressions/*) through the command line:
# `navmc check FILE` must exit 0 (valid) or 2 (one-line error) within 20 s, never
# crash; when the file's first line is a `key.path=value` override (not a
# comment), so must `navmc check tests/fuzz/base.yaml --set LINE` (the fuzzer's
# second use of it). A line "# expect: TEXT" in the file: that check (the --set
# one for an override) must give exit 2 with TEXT on stderr.
# usage: check_regressions.sh NAVMC_BINARY FUZZ_DIR
set -u
NAVMC="$1"
DIR="$2"
fail=0
count=0
check() {  # label, expected text ("" : exit 0 or 2), command...
  c_label="$1"; c_expect="$2"; shift 2
  c_out="$(timeout 20 "$@" 2>&1 >/dev/null)"
  c_rc=$?
  if [ -n "$c_expect" ]; then
    case "$c_rc:$c_out" in
      2:*"$c_expect"*) echo "ok   $c_label: $c_out" ;;
      *) echo "FAIL $c_label: exit $c_rc, expected 2 and '$c_expect': $c_out"; fail=1 ;;
    esac
    return
  fi
  case "$c_rc" in
    0|2) echo "ok   $c_label: exit $c_rc${c_out:+: $(printf '%s' "$c_out" | head -n 1)}" ;;
    *) echo "FAIL $c_label: exit $c_rc: $c_out"; fail=1 ;;
  esac
}
for f in "$DIR"/regressions/*; do
  [ -f "$f" ] || continue
  case "$f" in *.md) continue ;; esac
  count=$((count + 1))
  name="$(basename "$f")"
  expect="$(sed -n 's/^# expect: //p' "$f" | head -n 1)"
  line="$(head -n 1 "$f")"
  case "$line" in
    \#*) override="" ;;
    *=*) override="$line" ;;
    *) override="" ;;
  esac
  if [ -n "$override" ]; then
    check "$name" "" "$NAVMC" check "$f"
    check "$name as --set" "$expect" "$NAVMC" check "$DIR/base.yaml" --set "$override"
  else
    check "$name" "$expect" "$NAVMC" check "$f"
  fi
done
echo "$count fuzz regressions checked"
exit $fail
