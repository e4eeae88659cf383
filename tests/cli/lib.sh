# Shared by the command-line test scripts (source it after setting `build`): a scratch folder,
# the pass/fail counters, and the checks. finish prints the closing line ctest's reader counts
# ("N passed, N failed") and fails when anything did.
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
passes=0
pass() { echo "ok: $1"; passes=$((passes + 1)); }
fail() { echo "FAIL: $1"; failures=$((failures + 1)); }
# check DESCRIPTION EXPECTED_EXIT PATTERN COMMAND...: the command's exit code, and (unless
# PATTERN is empty) an extended regular expression its standard error must match. Memory
# (CHECK_MEMORY_KB, default 4 GiB of address space) and time (CHECK_SECONDS, default 120) are
# capped, so a tool that allocates from a header or reads an endless input fails here instead
# of taking the machine.
check() {
  local what=$1 expected=$2 pattern=$3
  shift 3
  (ulimit -v "${CHECK_MEMORY_KB:-4194304}"; timeout "${CHECK_SECONDS:-120}" "$@") \
    > "$work/out.txt" 2> "$work/err.txt" < /dev/null
  local got=$?
  if [ "$got" -ne "$expected" ]; then
    fail "$what: exit $got, expected $expected"; sed 's/^/    /' "$work/err.txt" | tail -n 5
  elif [ -n "$pattern" ] && ! grep -Eq -- "$pattern" "$work/err.txt"; then
    fail "$what: stderr lacks /$pattern/"; sed 's/^/    /' "$work/err.txt" | tail -n 5
  else
    pass "$what"
  fi
}
# exists DESCRIPTION FILE...: every one exists and is not empty.
exists() {
  local what=$1 missing=""
  shift
  for f in "$@"; do [ -s "$f" ] || missing="$missing $f"; done
  if [ -z "$missing" ]; then pass "$what"; else fail "$what:$missing missing"; fi
}
finish() {
  echo "$passes passed, $failures failed"
  [ "$failures" -eq 0 ]
}
