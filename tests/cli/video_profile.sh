#!/usr/bin/env bash
# The video profile end to end through the tools (spec/bitstream.md §13): stereocast-enc with
# --bitrate and --quality on a synthetic sequence, the file size against rate × duration,
# decoding, and the base view: stereocast-inspect --extract-base-view into every container,
# decoded by Debian's ffmpeg, must give the receiver's own pictures bit for bit (the CRC-32 of
# each of view 0's texture pictures in --log, spec §9.2); ffprobe must see an HEVC video track.
# Also the flags' usage errors. Run by ctest as cli.video_profile.
# Usage: video_profile.sh BUILD_DIR
set -u
build=$1
source "$(dirname "$0")/lib.sh"
command -v ffmpeg > /dev/null || { echo "ffmpeg is not installed (.ci/install-deps): skipped"; exit 0; }
synth=$build/samples/stereocast-synth
enc=$build/encoder/stereocast-enc
dec=$build/decoder/stereocast-dec
inspect=$build/bitstream/tools/stereocast-inspect

# 25 frames (1 s at 25 frames/s) of the moving boxes, an odd size (pictures padded to even).
"$synth" sequence --scene boxes --frames 25 --size 321x181 -o "$work/s" > /dev/null 2>&1 ||
  { echo "synth failed"; exit 1; }
s=$work/s
intra=(--left "$s/left_%04d.png" --right "$s/right_%04d.png" --delta-left "$s/left_delta_%04d.exr"
       --delta-right "$s/right_delta_%04d.exr" --rig "$s/rig.json")
inputs=("${intra[@]}" --video-preset ultrafast)

for rate in 400k 1.5M; do
  check "--bitrate $rate encodes" 0 "" "$enc" "${inputs[@]}" --bitrate "$rate" -o "$work/r.scast"
  bytes=$(stat -c %s "$work/r.scast")
  python3 - "$rate" "$bytes" <<'PY' && pass "--bitrate $rate: $bytes bytes within 10% of rate x 1 s" || fail "--bitrate $rate: $bytes bytes"
import sys
rate = float(sys.argv[1].rstrip('kM')) * (1e3 if sys.argv[1].endswith('k') else 1e6)
sys.exit(0 if abs(int(sys.argv[2]) * 8 / rate - 1) <= 0.10 else 1)
PY
done

# The same 25 frames with EuRoC's 20 frames/s in a timestamps file: 1.25 s of programme, so
# the rate control must work from the times, not from --fps's default of 25.
python3 -c 'print("frame,timestamp_ns"); [print(f"{i},{1403715273262142976 + i * 50000000}") for i in range(25)]' > "$work/ts20.csv"
check "--bitrate 1M with --timestamps encodes" 0 "" "$enc" "${inputs[@]}" --bitrate 1M \
  --timestamps "$work/ts20.csv" -o "$work/t.scast"
bytes=$(stat -c %s "$work/t.scast")
python3 -c "import sys; sys.exit(0 if abs($bytes * 8 / 1.25e6 - 1) <= 0.10 else 1)" &&
  pass "--bitrate 1M at 20 frames/s: $bytes bytes within 10% of rate x 1.25 s" ||
  fail "--bitrate 1M at 20 frames/s: $bytes bytes, not within 10% of 156250"

# Times 0.5 ms apart give 2000 frames/s, beyond what the video profile takes: an inconsistent
# input (exit 3) that names the timestamps file, before anything is encoded.
python3 -c 'print("frame,timestamp_ns"); [print(f"{i},{i * 500000}") for i in range(25)]' > "$work/ts2000.csv"
check "--timestamps at 2000 frames/s is refused, naming the file" 3 "ts2000.csv.*2000" "$enc" \
  "${inputs[@]}" --bitrate 1M --timestamps "$work/ts2000.csv" -o "$work/fast.scast"

check "--quality 30 --gop 0.4 encodes" 0 "" "$enc" "${inputs[@]}" --quality 30 --gop 0.4 -o "$work/q.scast"
check "the stream is valid" 0 "" "$inspect" --check "$work/q.scast"
ra=$("$inspect" --json "$work/q.scast" | python3 -c '
import json, sys
print(" ".join(str(u["index"]) for u in json.load(sys.stdin)["units"] if u["random_access"]))')
[ "$ra" = "0 10 20" ] && pass "random-access units every 0.4 s: $ra" || fail "random-access units: $ra"
check "stereocast-dec renders it" 0 "" "$dec" "$work/q.scast" --cameras "$s/rig.json" -o "$work/views"
exists "views of every unit" "$work/views/left_000024.png" "$work/views/right_000000.png"

# The receiver's CRC-32 of view 0's texture pictures, unit by unit.
"$inspect" --log "$work/q.scast" | awk '$1 == "unit" && $6 == 0 {print $11}' > "$work/receiver.txt"
for ext in hevc mkv mp4 ts; do
  check "--extract-base-view .$ext" 0 "" "$inspect" --extract-base-view "$work/base.$ext" "$work/q.scast"
  ffmpeg -loglevel error -i "$work/base.$ext" -f rawvideo -pix_fmt yuv420p "$work/base_$ext.yuv" < /dev/null
  python3 - "$work/base_$ext.yuv" 322 182 > "$work/player_$ext.txt" <<'PY'
import sys, zlib
data = open(sys.argv[1], "rb").read()
w, h = int(sys.argv[2]), int(sys.argv[3])
size = w * h + 2 * ((w + 1) // 2) * ((h + 1) // 2)
for i in range(0, len(data), size):
    print("%08x" % zlib.crc32(data[i:i + size]))
PY
  if cmp -s "$work/receiver.txt" "$work/player_$ext.txt" && [ -s "$work/receiver.txt" ]; then
    pass ".$ext: ffmpeg's pictures equal the receiver's ($(wc -l < "$work/receiver.txt") pictures)"
  else
    fail ".$ext: ffmpeg's pictures differ from the receiver's"
  fi
done
for ext in mkv ts; do
  probe=$(ffprobe -v error -select_streams v:0 -show_entries stream=codec_name,width,height \
          -of csv=p=0 "$work/base.$ext" < /dev/null | awk NF | sort -u)
  [ "$probe" = "hevc,322,182" ] && pass "ffprobe sees the base view in .$ext: $probe" ||
    fail "ffprobe on .$ext: '$probe'"
done

# Usage errors name their flag (exit 1); an intra stream has no base view (exit 2).
check "--bitrate 0" 1 "--bitrate" "$enc" "${inputs[@]}" --bitrate 0 -o "$work/x.scast"
check "--bitrate abc" 1 "--bitrate" "$enc" "${inputs[@]}" --bitrate abc -o "$work/x.scast"
check "--gop -1" 1 "--gop" "$enc" "${inputs[@]}" --quality 28 --gop -1 -o "$work/x.scast"
check "--quality 52" 1 "--quality" "$enc" "${inputs[@]}" --quality 52 -o "$work/x.scast"
check "--bitrate with --quality" 1 "excludes" "$enc" "${inputs[@]}" --bitrate 1M --quality 20 -o "$work/x.scast"
check "--gop without the video profile" 1 "need --bitrate or --quality" "$enc" "${inputs[@]}" --gop 2 -o "$work/x.scast"
check "--video-preset unknown" 1 "preset" "$enc" "${inputs[@]}" --quality 28 --video-preset warp -o "$work/x.scast"
"$enc" "${intra[@]}" --frames 2 -o "$work/intra.scast" > /dev/null 2>&1 || true
check "no base view in an intra stream" 2 "no ordinary base view" "$inspect" --extract-base-view "$work/b.mkv" "$work/intra.scast"
check "an unknown base-view container" 2 "\.mkv" "$inspect" --extract-base-view "$work/b.avi" "$work/q.scast"
finish
