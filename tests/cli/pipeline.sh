#!/usr/bin/env bash
# The command-line chain as a user runs it: render a pair, encode it, inspect and decode the
# stream for cameras and for a tracked viewer; then the errors a user meets. Run by ctest.
# Usage: pipeline.sh BUILD_DIR SOURCE_DIR
set -u
build=$1
source=$2
source "$(dirname "$0")/lib.sh"

synth=$build/samples/stereocast-synth
enc=$build/encoder/stereocast-enc
inspect=$build/bitstream/tools/stereocast-inspect
dec=$build/decoder/stereocast-dec

check "render a pair" 0 "" "$synth" pair --scene slanted --size 160x120 -o "$work/pair"
check "encode it with its exact δ" 0 "" "$enc" --left "$work/pair/left.png" --right "$work/pair/right.png" \
  --rig "$work/pair/rig.json" --delta-left "$work/pair/left_delta.exr" \
  --delta-right "$work/pair/right_delta.exr" -o "$work/s.scast"
check "inspect --check accepts the stream" 0 "" "$inspect" --check "$work/s.scast"

cat > "$work/cams.json" <<'JSON'
{"cameras": [{"name": "middle", "width": 160, "height": 120,
  "K": [[160, 0, 79.5], [0, 160, 59.5], [0, 0, 1]], "R": [[1, 0, 0], [0, 1, 0], [0, 0, 1]],
  "C": [0.5, 0, 0]}]}
JSON
check "decode for a camera file" 0 "" "$dec" "$work/s.scast" --cameras "$work/cams.json" -o "$work/cams" \
  --delta "$work/cams/delta" --holes "$work/cams/holes"
exists "the camera's image" "$work/cams/middle.png"
exists "the camera's δ'" "$work/cams/delta/middle.exr"
exists "the camera's holes" "$work/cams/holes/middle.png"

head -4 "$source/samples/tracks/sway.csv" > "$work/track.csv"
check "decode for a head track, top-bottom" 0 "" "$dec" "$work/s.scast" \
  --display "$source/samples/displays/desktop_preview.json" --track "$work/track.csv" \
  --layout top-bottom -o "$work/tb"
exists "a top-bottom frame" "$work/tb/000002.png"
check "decode for a head track, separate, 2 threads" 0 "" "$dec" "$work/s.scast" \
  --display "$source/samples/displays/desktop_preview.json" --track "$work/track.csv" \
  --threads 2 -o "$work/sep2"
check "decode for a head track, separate, 1 thread" 0 "" "$dec" "$work/s.scast" \
  --display "$source/samples/displays/desktop_preview.json" --track "$work/track.csv" \
  --threads 1 -o "$work/sep1"
if cmp -s "$work/sep1/000001_left.png" "$work/sep2/000001_left.png"; then
  pass "output identical for 1 and 2 threads"
else
  fail "output differs between 1 and 2 threads"
fi

check "decode with 40 ms of pose prediction" 0 "" "$dec" "$work/s.scast" \
  --display "$source/samples/displays/desktop_preview.json" --track "$work/track.csv" \
  --predict-ms 40 -o "$work/predicted"
if cmp -s "$work/predicted/000002_left.png" "$work/sep1/000002_left.png"; then
  fail "prediction did not move the moving head"
else
  pass "prediction moves the moving head"
fi

check "decode in the real-time configuration" 0 "" "$dec" "$work/s.scast" \
  --display "$source/samples/displays/desktop_preview.json" --track "$work/track.csv" \
  --real-time -o "$work/real_time"
if cmp -s "$work/real_time/000001_left.png" "$work/sep1/000001_left.png"; then
  fail "--real-time rendered what the default does"
else
  pass "--real-time renders with its own configuration"
fi

# What users get wrong.
check "a missing stream" 2 "" "$dec" "$work/none.scast" --cameras "$work/cams.json" -o "$work/x"
head -c 100 "$work/s.scast" > "$work/cut.scast"
check "a truncated stream" 2 "" "$dec" "$work/cut.scast" --cameras "$work/cams.json" -o "$work/x"
check "inspect --check refuses it" 1 "" "$inspect" --check "$work/cut.scast"
printf 'X,Y,Z,Yaw,Pitch,Roll\n0,0,0,0,0,0\n0.7,0,0,0,0,0\n' > "$work/behind.csv"
check "an eye behind the screen" 4 "" "$dec" "$work/s.scast" \
  --display "$source/samples/displays/desktop_preview.json" --track "$work/behind.csv" -o "$work/behind"
exists "the valid sample is still rendered" "$work/behind/000000_left.png"
printf '0,0,0,0.6,1,0,0,0\n0.1,0,0,x,1,0,0,0\n' > "$work/bad.csv"
check "a malformed track line" 2 "" "$dec" "$work/s.scast" \
  --display "$source/samples/displays/desktop_preview.json" --track "$work/bad.csv" -o "$work/bad"
grep -q "bad.csv:2" "$work/err.txt" && pass "the error names the line" || fail "no line number"
check "neither --cameras nor --display" 1 "" "$dec" "$work/s.scast" -o "$work/x"
check "an unknown --colour" 1 "" "$dec" "$work/s.scast" --display \
  "$source/samples/displays/desktop_preview.json" --track "$work/track.csv" --colour nearest \
  -o "$work/x"
check "--real-time with colours read back bilinearly" 0 "" "$dec" "$work/s.scast" --display \
  "$source/samples/displays/desktop_preview.json" --track "$work/track.csv" --real-time \
  --colour bilinear -o "$work/rtb"
exists "its frames are written" "$work/rtb/000000_left.png"

# Occlusion layers (spec/bitstream.md §8.2): written, seen by the inspector, decoded.
check "encode with occlusion layers" 0 "" "$enc" --left "$work/pair/left.png" \
  --right "$work/pair/right.png" --rig "$work/pair/rig.json" \
  --delta-left "$work/pair/left_delta.exr" --delta-right "$work/pair/right_delta.exr" \
  --occlusion-layer inpainted -o "$work/layered.scast"
if grep -Eq "occlusion layers: [1-9][0-9]* samples" "$work/out.txt"; then
  pass "the summary counts the layers' samples"
else
  fail "the summary counts the layers' samples"
fi
if [ "$("$inspect" "$work/layered.scast" | grep -c "occlusion layer")" = 2 ]; then
  pass "inspect shows a layer for each view"
else
  fail "inspect shows a layer for each view"
fi
check "decode the layered stream for a camera file" 0 "" "$dec" "$work/layered.scast" \
  --cameras "$work/cams.json" -o "$work/layered"
exists "its image" "$work/layered/middle.png"
check "an unknown --occlusion-layer" 1 "occlusion-layer" "$enc" --left "$work/pair/left.png" \
  --right "$work/pair/right.png" --occlusion-layer nearest -o "$work/x.scast"

finish
