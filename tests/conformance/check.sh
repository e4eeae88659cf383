#!/usr/bin/env bash
# Checks the committed conformance suite with the tools of a build:
#   1. the generator reproduces every committed file byte for byte (the format is frozen:
#      a change that alters old streams fails here);
#   2. stereocast-inspect --check accepts every valid stream and rejects every invalid one
#      with the manifest's error id;
#   3. stereocast-inspect --log of every stream, valid or not, equals the committed .log.
# usage: tests/conformance/check.sh BUILD_DIR
set -euo pipefail
build=$1
suite=$(cd "$(dirname "$0")" && pwd)
inspect="$build/bitstream/tools/stereocast-inspect"
gen="$build/bitstream/tools/stereocast-conformance-gen"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

"$gen" "$tmp" >/dev/null
for f in "$tmp"/*; do
  cmp "$f" "$suite/$(basename "$f")" || { echo "conformance: $(basename "$f") differs from the generator's"; exit 1; }
done

schema="$suite/../../spec/inspect.schema.json"
validate_json() {  # against spec/inspect.schema.json, where python3-jsonschema is installed
  python3 - "$schema" "$1" <<'PY'
import json, sys
try:
    import jsonschema
except ImportError:
    sys.exit(0)
jsonschema.validate(json.load(open(sys.argv[2])), json.load(open(sys.argv[1])))
PY
}

n=0
while IFS=$'\t' read -r file valid error; do
  n=$((n + 1))
  status=0
  "$inspect" --log "$suite/$file" >"$tmp/log" || status=$?
  diff "$tmp/log" "$suite/${file%.scast}.log" || { echo "conformance: $file: --log differs"; exit 1; }
  if [ "$valid" = true ]; then
    [ "$status" = 0 ] || { echo "conformance: $file: --log exits $status"; exit 1; }
    "$inspect" --check "$suite/$file" >/dev/null
    "$inspect" --json "$suite/$file" >"$tmp/inspect.json"
    validate_json "$tmp/inspect.json"
  else
    "$inspect" --json "$suite/$file" >"$tmp/inspect.json" || true
    validate_json "$tmp/inspect.json"
    if msg=$("$inspect" --check "$suite/$file" 2>&1); then
      echo "conformance: $file accepted but must fail with $error"; exit 1
    fi
    case "$msg" in
      *"invalid: $error at byte"*) ;;
      *) echo "conformance: $file: expected $error, got: $msg"; exit 1 ;;
    esac
  fi
done < <(python3 -c '
import json, sys
for e in json.load(open(sys.argv[1])):
    print(e["file"], "true" if e["valid"] else "false", e.get("error", ""), sep="\t")
' "$suite/manifest.json")
echo "conformance: $n streams verified"
