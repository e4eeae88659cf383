#!/usr/bin/env bash
# stereocast-synth sequence as a user runs it: the files it promises, with and without a moving
# rig, truth cameras and photographs (made here: a rendered pair's image), and the errors a
# user meets. Run by ctest (cli.synth_sequence).
# Usage: synth_sequence.sh BUILD_DIR
set -u
build=$1
synth=$build/samples/stereocast-synth
enc=$build/encoder/stereocast-enc
source "$(dirname "$0")/lib.sh"
absent() {  # absent DESCRIPTION FILE
  if [ -e "$2" ]; then fail "$1: $2 should not exist"; else pass "$1"; fi
}

cat > "$work/cams.json" <<'JSON'
{"cameras": [{"name": "middle", "width": 32, "height": 24,
  "K": [[32, 0, 15.5], [0, 32, 11.5], [0, 0, 1]], "R": [[1, 0, 0], [0, 1, 0], [0, 0, 1]],
  "C": [0.5, 0, 0]}]}
JSON
s=$work/static
check "a static rig, 3 frames, with truth" 0 "" \
  "$synth" sequence --scene occluders --frames 3 --size 64x48 --truth "$work/cams.json" -o "$s"
exists "its images, δ maps, rig and times" "$s"/{left,right}_000{0,1,2}.png \
  "$s"/{left,right}_delta_000{0,1,2}.exr "$s/rig.json" "$s/timestamps.csv"
exists "its truth views" "$s"/truth/middle_000{0,1,2}.png
absent "no fourth frame" "$s/left_0003.png"
absent "no per-frame rigs for a static rig" "$s/rig_0000.json"
if [ "$(cat "$s/timestamps.csv")" = $'frame,timestamp_ns\n0,0\n1,40000000\n2,80000000' ]; then
  pass "timestamps at 25 fps"
else
  fail "timestamps at 25 fps: $(cat "$s/timestamps.csv")"
fi
if cmp -s "$s/left_0000.png" "$s/left_0002.png"; then fail "frames 0 and 2 are the same"; else pass "frames differ"; fi

m=$work/moving
check "a moving rig" 0 "" "$synth" sequence --scene slanted --frames 2 --size 64x48 --rig-motion -o "$m"
exists "a rig per frame, and rig.json" "$m"/rig_000{0,1}.json "$m/rig.json"
if cmp -s "$m/rig.json" "$m/rig_0000.json"; then pass "rig.json is frame 0's"; else fail "rig.json is not frame 0's"; fi
if cmp -s "$m/rig_0000.json" "$m/rig_0001.json"; then fail "the rig does not move"; else pass "the rig moves"; fi

check "a picture to photograph" 0 "" "$synth" pair --scene boxes --size 48x36 -o "$work/picture"
p=$work/photo
check "the photo scene at 30 fps" 0 "" "$synth" sequence --scene photo --texture-image \
  "$work/picture/left.png" "$work/picture/right.png" --frames 3 --size 64x48 --fps 30 -o "$p"
exists "its frames" "$p"/{left,right}_000{0,1,2}.png "$p"/{left,right}_delta_000{0,1,2}.exr
if [ "$(cut -d, -f2 "$p/timestamps.csv" | tr '\n' ' ')" = "timestamp_ns 0 33333333 66666667 " ]; then
  pass "timestamps at 30 fps"
else
  fail "timestamps at 30 fps: $(cat "$p/timestamps.csv")"
fi

if [ -x "$enc" ]; then
  check "the encoder reads the sequence with its exact δ and times" 0 "" "$enc" \
    --left "$s/left_%04d.png" --right "$s/right_%04d.png" --rig "$s/rig.json" \
    --delta-left "$s/left_delta_%04d.exr" --delta-right "$s/right_delta_%04d.exr" \
    --timestamps "$s/timestamps.csv" -o "$work/s.scast"
else
  echo "skip: no $enc to encode the sequence with"
fi

e=$work/errors
check "--frames 0" 1 "frames" "$synth" sequence --frames 0 -o "$e"
check "--frames over 100000" 1 "100000" "$synth" sequence --frames 100001 -o "$e"
check "a side over 16384" 1 "16384" "$synth" sequence --size 16385x16 -o "$e"
check "a zero side" 1 "--size" "$synth" sequence --size 0x16 -o "$e"
check "an unknown scene" 1 "teapot" "$synth" sequence --scene teapot -o "$e"
check "a missing texture image" 1 "$work/none.png" \
  "$synth" sequence --scene photo --texture-image "$work/none.png" -o "$e"
check "the photo scene without photographs" 1 "--texture-image" "$synth" sequence --scene photo -o "$e"
check "a photograph for another scene" 1 "--texture-image" \
  "$synth" sequence --scene boxes --texture-image "$work/picture/left.png" -o "$e"
check "--fps 0" 1 "fps" "$synth" sequence --fps 0 -o "$e"
check "a missing truth file" 1 "$work/none.json" "$synth" sequence --truth "$work/none.json" -o "$e"
absent "nothing written for bad input" "$e"
check "--help" 0 "" "$synth" sequence --help
if grep -q "stereocast-synth sequence --scene" "$work/out.txt"; then pass "--help has an example"; else fail "--help has no example"; fi

finish
