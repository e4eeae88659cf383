#!/usr/bin/env bash
# The whole broadcast chain on the embedded synthetic scene:
#   1. render a hyper-stereo reference pair with exact generalized disparity (stereocast-synth),
#   2. encode it into a stream, using the exact δ as given (stereocast-enc),
#   3. check the stream (stereocast-inspect),
#   4. receive it for a head swaying in front of a desktop monitor: red-cyan anaglyph frames
#      (stereocast-dec; --layout separate gives the two eye views instead).
# Usage: samples/run_demo.sh [BUILD_DIR] [OUTPUT_DIR] [SCENE]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-build}
out=${2:-out/demo}
scene=${3:-boxes}

mkdir -p "$out"
"$build/samples/stereocast-synth" pair --scene "$scene" --size 640x480 -o "$out/pair" > /dev/null
"$build/encoder/stereocast-enc" --left "$out/pair/left.png" --right "$out/pair/right.png" \
  --rig "$out/pair/rig.json" --delta-left "$out/pair/left_delta.exr" \
  --delta-right "$out/pair/right_delta.exr" -o "$out/$scene.scast"
"$build/bitstream/tools/stereocast-inspect" --check "$out/$scene.scast"
"$build/decoder/stereocast-dec" "$out/$scene.scast" --display "$here/displays/desktop_preview.json" \
  --track "$here/tracks/sway.csv" --layout anaglyph --threads 2 -o "$out/anaglyph"
echo "demo: anaglyph frames in $out/anaglyph/NNNNNN.png (red-cyan glasses: red on the left eye)"
