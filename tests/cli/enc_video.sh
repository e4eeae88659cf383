#!/usr/bin/env bash
# stereocast-enc on programmes: videos (left and right files, frame-packed pictures), frame
# ranges, timestamps, grey and 16-bit pictures, lens distortion, and the inputs it must refuse
# with a clear message and its documented exit code. The videos are made here with the ffmpeg
# command-line tool from a rendered pair. Run by ctest as cli.enc_video.
# Usage: enc_video.sh BUILD_DIR
set -u
build=$1
source "$(dirname "$0")/lib.sh"
# same TEXT_A TEXT_B DESCRIPTION
same() { if [ -n "$1" ] && [ "$1" = "$2" ]; then pass "$3"; else fail "$3: '$1' vs '$2'"; fi; }

command -v ffmpeg > /dev/null || { echo "ffmpeg is not installed (.ci/install-deps): skipped"; exit 0; }
synth=$build/samples/stereocast-synth
enc=$build/encoder/stereocast-enc
inspect=$build/bitstream/tools/stereocast-inspect
ff() { ffmpeg -loglevel error -y "$@" < /dev/null; }
"$synth" pair --scene slanted --size 160x120 -o "$work/p" > /dev/null 2>&1 || { echo "synth failed"; exit 1; }
p=$work/p
# Five frames of each view at 25 frames/s (H.264 4:2:0, what programmes are).
for side in left right; do
  ff -loop 1 -i "$p/$side.png" -frames:v 5 -r 25 -c:v libx264 -pix_fmt yuv420p -crf 10 "$work/$side.mp4"
done
ff -i "$work/left.mp4" -i "$work/right.mp4" -filter_complex hstack "$work/sbs.mp4"
ff -i "$work/left.mp4" -i "$work/right.mp4" -filter_complex vstack "$work/tab.mp4"
ff -i "$work/sbs.mp4" -vf scale=160:120 "$work/sbs_half.mp4"
ff -i "$work/tab.mp4" -vf scale=160:120 "$work/tab_half.mp4"
# unit_ts FILE: "index:timestamp" of each unit, from the checked stream's log.
unit_ts() { "$inspect" --log "$1" | awk '$1 == "unit" && $5 == "view" && $6 == 0 {printf "%s:%s ", $2, $4}'; }

echo "# left and right videos"
check "a pair of videos with its rig, frames 1..3" 0 "3/3 frames" \
  "$enc" --left "$work/left.mp4" --right "$work/right.mp4" --rig "$p/rig.json" \
  --start 1 --frames 3 -o "$work/v.scast"
check "its stream is valid" 0 "" "$inspect" --check "$work/v.scast"
same "$(unit_ts "$work/v.scast")" "1:3600 2:7200 3:10800 " "the units carry the videos' times (1/90000 s) and frame indices"

echo "# frame-packed pictures"
for packing in sbs tab sbs-half tab-half; do
  file=$work/${packing/-/_}.mp4
  check "--packing $packing" 0 "" "$enc" --frame-packed "$file" --packing "$packing" \
    --rig "$p/rig.json" --frames 1 -o "$work/$packing.scast"
  check "--packing $packing: the stream's views are 160x120" 0 "" \
    grep -q "160x120" <("$inspect" "$work/$packing.scast")
done
ff -f lavfi -i testsrc=size=161x120:rate=25 -frames:v 2 -c:v ffv1 "$work/odd.mkv"
check "side by side with an odd width" 3 "odd.mkv is 161x120: side-by-side packing needs an even width" \
  "$enc" --frame-packed "$work/odd.mkv" --packing sbs -o "$work/x.scast"
ff -f lavfi -i testsrc=size=160x121:rate=25 -frames:v 2 -c:v ffv1 "$work/odd_h.mkv"
check "top and bottom with an odd height" 3 "even height" \
  "$enc" --frame-packed "$work/odd_h.mkv" --packing tab-half -o "$work/x.scast"
check "--packing without --frame-packed" 1 "" \
  "$enc" --left "$work/left.mp4" --packing sbs -o "$work/x.scast"
check "--frame-packed without --packing" 1 "" "$enc" --frame-packed "$work/sbs.mp4" -o "$work/x.scast"
check "an unknown packing" 1 "sbs, sbs-half, tab or tab-half" \
  "$enc" --frame-packed "$work/sbs.mp4" --packing row -o "$work/x.scast"

echo "# inputs that do not go together"
ff -loop 1 -i "$p/right.png" -frames:v 4 -r 25 -c:v libx264 -pix_fmt yuv420p "$work/right4.mp4"
check "left and right of different frame counts" 3 "left.mp4 has 5 frames but --right .*right4.mp4 has 4" \
  "$enc" --left "$work/left.mp4" --right "$work/right4.mp4" -o "$work/x.scast"
check "--frames takes their common part" 0 "" \
  "$enc" --left "$work/left.mp4" --right "$work/right4.mp4" --rig "$p/rig.json" --start 2 --frames 2 -o "$work/x.scast"
ff -loop 1 -i "$p/right.png" -frames:v 5 -r 30 -c:v libx264 -pix_fmt yuv420p "$work/right30.mp4"
check "left and right of different rates" 3 "25/1 frames/s but --right .*right30.mp4 at 30/1" \
  "$enc" --left "$work/left.mp4" --right "$work/right30.mp4" -o "$work/x.scast"
ff -loop 1 -i "$p/right.png" -frames:v 5 -r 25 -vf scale=128:96 -c:v libx264 -pix_fmt yuv420p "$work/small.mp4"
check "left and right of different sizes" 3 "left.mp4 is 160x120 but --right .*small.mp4 is 128x96" \
  "$enc" --left "$work/left.mp4" --right "$work/small.mp4" -o "$work/x.scast"
# Matroska gives no frame count: the difference shows when one ends.
ff -i "$work/left.mp4" -c:v ffv1 "$work/left.mkv"
ff -i "$work/right4.mp4" -c:v ffv1 "$work/right4.mkv"
check "different frame counts found at the end" 3 "right4.mkv ends after frame 3 \(give --frames 4" \
  "$enc" --left "$work/left.mkv" --right "$work/right4.mkv" --rig "$p/rig.json" -o "$work/x.scast"
check "--start past the end" 1 "--start 5: the input has 5 frames" \
  "$enc" --left "$work/left.mp4" --right "$work/right.mp4" --start 5 -o "$work/x.scast"
check "--timestamps with a video" 1 "is a video and carries its own" \
  "$enc" --left "$work/left.mp4" --right "$work/right.mp4" --timestamps "$p/rig.json" -o "$work/x.scast"

echo "# files that are not videos"
printf 'not a video' > "$work/junk.mp4"
check "a file FFmpeg cannot open" 2 "junk.mp4: not a video" \
  "$enc" --left "$work/junk.mp4" --right "$work/right.mp4" -o "$work/x.scast"
ff -f lavfi -i sine=duration=1 "$work/audio.m4a"
check "a file without a video stream" 2 "audio.m4a: has no video stream" \
  "$enc" --left "$work/audio.m4a" --right "$work/right.mp4" -o "$work/x.scast"
head -c 20000 "$work/left.mkv" > "$work/cut.mkv"
check "a video cut short (decoding stops cleanly)" 3 "cut.mkv ends after frame" \
  "$enc" --left "$work/cut.mkv" --right "$work/right.mp4" --rig "$p/rig.json" -o "$work/x.scast"

echo "# image sequences: ranges and timestamps"
mkdir -p "$work/seq"
for i in 0 1 2; do
  cp "$p/left.png" "$work/seq/l_$i.png"
  cp "$p/right.png" "$work/seq/r_$i.png"
done
printf 'frame,timestamp_ns\n0,1403715273262142976\n1,1403715273312143104\n2,1403715273362142976\n' > "$work/ts.csv"
check "a sequence with --timestamps" 0 "" "$enc" --left "$work/seq/l_%d.png" --right "$work/seq/r_%d.png" \
  --rig "$p/rig.json" --delta-left "$p/left_delta.exr" --delta-right "$p/right_delta.exr" \
  --timestamps "$work/ts.csv" --start 1 -o "$work/ts.scast"
# 1403715273312143104 ns = 126334374598092.879 ticks of 1/90000 s.
same "$(unit_ts "$work/ts.scast")" "1:126334374598093 2:126334374602593 " "timestamp_ns becomes ticks of 1/90000 s, rounded"
check "a sequence with --fps" 0 "" "$enc" --left "$work/seq/l_%d.png" --right "$work/seq/r_%d.png" \
  --delta-left "$p/left_delta.exr" --delta-right "$p/right_delta.exr" --fps 10 --frames 2 -o "$work/fps.scast"
same "$(unit_ts "$work/fps.scast")" "0:0 1:9000 " "frame / --fps without --timestamps"
printf 'frame,timestamp_ns\n0,100\n2,300\n' > "$work/gap.csv"
check "a frame without a timestamp" 2 "gap.csv: no timestamp for frame 1" \
  "$enc" --left "$work/seq/l_%d.png" --right "$work/seq/r_%d.png" --delta-left "$p/left_delta.exr" \
  --delta-right "$p/right_delta.exr" --timestamps "$work/gap.csv" -o "$work/x.scast"
printf 'frame,timestamp_ns\n0,300\n1,200\n' > "$work/back.csv"
check "timestamps that go back" 2 "back.csv: line 3: .*must increase" \
  "$enc" --left "$work/seq/l_%d.png" --timestamps "$work/back.csv" -o "$work/x.scast"
rm "$work/seq/r_2.png"
check "sequences of different lengths" 3 "has 3 frames but --right .* has 2" \
  "$enc" --left "$work/seq/l_%d.png" --right "$work/seq/r_%d.png" -o "$work/x.scast"

echo "# grey and 16-bit pictures"
# A 16-bit grey picture with every kind of low byte, as a PNG and as a lossless video: both
# readers give R = G = B = round(v·255/65535), so the texture planes are identical.
ff -f lavfi -i "color=black:s=160x120,format=gray16le" -vf "geq=lum='mod(X*397+Y*211,65536)'" -frames:v 1 "$work/g16.png"
ff -i "$work/g16.png" -c:v ffv1 -pix_fmt gray16le "$work/g16.mkv"
ff -i "$work/g16.png" -pix_fmt gray "$work/g8.png"
ff -i "$work/g8.png" -c:v ffv1 -pix_fmt gray "$work/g8.mkv"
ff -i "$work/g8.png" -pix_fmt rgb24 "$work/g8rgb.png"
texture_crc() { "$inspect" --log "$1" | awk '$1 == "unit" {print $11}' | head -1; }
for f in g16.png g16.mkv g8.mkv g8rgb.png; do
  "$enc" --left "$work/$f" --delta-left "$p/left_delta.exr" --rig "$p/rig.json" -o "$work/$f.scast" > /dev/null 2>&1 ||
    fail "encode $f"
done
same "$(texture_crc "$work/g16.mkv.scast")" "$(texture_crc "$work/g16.png.scast")" "a 16-bit grey video reads as the 16-bit PNG does"
same "$(texture_crc "$work/g8.mkv.scast")" "$(texture_crc "$work/g8rgb.png.scast")" "an 8-bit grey video becomes R = G = B"

echo "# lens distortion"
# The rendered pair's rig with a lens: it encodes, and the stream's cameras carry no lens.
with_lens() {
  python3 -c 'import json, sys
rig = json.load(open(sys.argv[1]))
for camera in rig["cameras"]: camera["distortion"] = [float(k) for k in sys.argv[2:]]
print(json.dumps(rig))' "$p/rig.json" "$@"
}
with_lens -0.05 0.01 0 0 > "$work/lens.json"
check "a rig with lens distortion" 0 "" "$enc" --left "$p/left.png" --right "$p/right.png" \
  --rig "$work/lens.json" -o "$work/lens.scast"
check "its stream is valid" 0 "" "$inspect" --check "$work/lens.scast"
with_lens -3 0 0 0 > "$work/fold.json"
check "a lens that folds within the image" 3 "folds" "$enc" --left "$p/left.png" --right "$p/right.png" \
  --rig "$work/fold.json" -o "$work/x.scast"

finish
