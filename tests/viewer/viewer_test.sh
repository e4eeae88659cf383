#!/usr/bin/env bash
# The viewer as a person uses it: a real window under Xvfb, screenshots taken from outside
# (ImageMagick's import), keys sent with xdotool. Checks that the window shows the expected
# stereo picture (the anaglyph stereocast-dec renders for the same head), is not blank, and
# changes when the head moves. Run by .ci/run (needs xvfb, xdotool, imagemagick).
# Usage: viewer_test.sh BUILD_DIR SOURCE_DIR [SCREENSHOT_DIR]
set -euo pipefail
build=$1
source=$2
shots=${3:-}
work=$(mktemp -d)
cleanup() { kill "${viewer_pid:-}" "${xvfb_pid:-}" 2> /dev/null || true; rm -rf "$work"; }
trap cleanup EXIT

"$build/samples/stereocast-synth" pair --scene boxes --size 480x360 -o "$work/pair" > /dev/null
"$build/encoder/stereocast-enc" --left "$work/pair/left.png" --right "$work/pair/right.png" \
  --rig "$work/pair/rig.json" --delta-left "$work/pair/left_delta.exr" \
  --delta-right "$work/pair/right_delta.exr" -o "$work/s.scast" > /dev/null
cat > "$work/display.json" <<'JSON'
{"screen": {"origin": [-0.26481, 0.14895, 0.0], "right": [1, 0, 0], "down": [0, -1, 0],
            "size_m": [0.531, 0.299], "resolution": [480, 270]},
 "viewer": {"nominal_distance_m": 0.6}}
JSON

display_number=97
while [ -e "/tmp/.X${display_number}-lock" ]; do display_number=$((display_number + 1)); done
Xvfb ":$display_number" -screen 0 1024x768x24 -nolisten tcp > "$work/xvfb.log" 2>&1 &
xvfb_pid=$!
export DISPLAY=":$display_number"
for _ in $(seq 50); do xdpyinfo > /dev/null 2>&1 && break; sleep 0.1; done

"$build/decoder/stereocast-view" "$work/s.scast" --display "$work/display.json" > "$work/view.log" 2>&1 &
viewer_pid=$!
window=$(timeout 20 xdotool search --sync --name '^stereocast-view$' | head -1)
sleep 2
import -window "$window" "$work/start.png"
xdotool windowfocus --sync "$window" 2> /dev/null || true
for _ in $(seq 8); do xdotool key --window "$window" Left; done
sleep 2
import -window "$window" "$work/moved.png"
xdotool key --window "$window" q
# A loaded machine may take a while to deliver the key and end the process: up to 10 s.
for _ in $(seq 100); do kill -0 "$viewer_pid" 2> /dev/null || break; sleep 0.1; done
if kill -0 "$viewer_pid" 2> /dev/null; then
  echo "FAIL: the viewer did not quit on 'q' within 10 s; its log:"
  cat "$work/view.log"
  exit 1
fi
viewer_pid=

# What the window should show at the start: the anaglyph for a head at the nominal position,
# in the viewer's real-time configuration.
printf 'X,Y,Z,Yaw,Pitch,Roll\n0,0,0,0,0,0\n' > "$work/nominal.csv"
"$build/decoder/stereocast-dec" "$work/s.scast" --display "$work/display.json" \
  --track "$work/nominal.csv" --layout anaglyph --real-time -o "$work/expected" > /dev/null

# Compare below the frame-time text (the top 40 rows).
crop() { convert "$1" -crop 480x230+0+40 +repage "$2"; }
crop "$work/start.png" "$work/start_c.png"
crop "$work/moved.png" "$work/moved_c.png"
crop "$work/expected/000000.png" "$work/expected_c.png"
spread=$(convert "$work/start_c.png" -format '%[fx:standard_deviation]' info:)
vs_expected=$(compare -metric PSNR "$work/start_c.png" "$work/expected_c.png" null: 2>&1 || true)
vs_moved=$(compare -metric PSNR "$work/start_c.png" "$work/moved_c.png" null: 2>&1 || true)
red_cyan=$(convert "$work/start_c.png" -format '%[fx:abs(mean.r-(mean.g+mean.b)/2)]' info:)
echo "screenshot: spread $spread, PSNR vs the expected anaglyph $vs_expected dB, vs after moving $vs_moved dB, red-cyan imbalance $red_cyan"
[ -n "$shots" ] && mkdir -p "$shots" && cp "$work/start.png" "$work/moved.png" "$shots/"

failures=0
awk "BEGIN{exit !($spread > 0.05)}" || { echo "FAIL: the window is blank"; failures=$((failures + 1)); }
awk "BEGIN{exit !(\"$vs_expected\" == \"inf\" || $vs_expected > 30)}" || { echo "FAIL: not the expected picture"; failures=$((failures + 1)); }
awk "BEGIN{exit !(\"$vs_moved\" != \"inf\" && $vs_moved < 30)}" || { echo "FAIL: the picture did not change when the head moved"; failures=$((failures + 1)); }
echo "$((4 - failures)) passed, $failures failed"
[ "$failures" -eq 0 ]
