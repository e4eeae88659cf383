#!/usr/bin/env bash
# The library example and stereocast-dec on the same stream give the same image, bit for bit:
# both go through the Decoder, with the same defaults. Run by ctest.
# Usage: library_example.sh BUILD_DIR
set -eu
build=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$build/samples/stereocast-synth" pair --scene occluders --size 200x150 -o "$work/pair" > /dev/null
"$build/samples/library_example" "$work/pair/left.png" "$work/pair/right.png" "$work/example.png" \
  "$work/s.scast"
# The example's half-way camera: f = width, principal point at the centre, C = (0.5, 0, 0).
cat > "$work/halfway.json" <<'JSON'
{"cameras": [{"name": "halfway", "width": 200, "height": 150, "C": [0.5, 0, 0],
  "K": [[200, 0, 99.5], [0, 200, 74.5], [0, 0, 1]], "R": [[1, 0, 0], [0, 1, 0], [0, 0, 1]]}]}
JSON
"$build/decoder/stereocast-dec" "$work/s.scast" --cameras "$work/halfway.json" -o "$work/dec" > /dev/null
# The pixels, not the files: the two may compress their PNGs differently.
pixels() {
  ffmpeg -loglevel error -i "$1" -f rawvideo -pix_fmt rgb24 -y "$1.rgb" && test -s "$1.rgb" &&
    md5sum < "$1.rgb"
}
if [ "$(pixels "$work/example.png")" = "$(pixels "$work/dec/halfway.png")" ]; then
  echo "1 passed, 0 failed"
else
  echo "library example and stereocast-dec differ"; echo "0 passed, 1 failed"; exit 1
fi
