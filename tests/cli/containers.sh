#!/usr/bin/env bash
# The programme in containers (spec/containers.md) through the tools: .scast -> .ts/.mkv/.mp4
# -> .scast byte for byte (stereocast-mux, and stereocast-enc -o out.ts directly), the same
# decoded planes (--log, spec/bitstream.md §9.2) and rendered views from a container as from
# the .scast, ffprobe and ffmpeg seeing the base view as an ordinary HEVC track (its pictures
# the receiver's, bit for bit), intra streams in TS, and the errors: a container without
# stereocast data, a TS cut mid-packet, an intra stream into Matroska, an unknown extension.
# Run by ctest as cli.containers. Usage: containers.sh BUILD_DIR
set -u
build=$1
source "$(dirname "$0")/lib.sh"
command -v ffprobe > /dev/null || { echo "ffmpeg is not installed (.ci/install-deps): skipped"; exit 0; }
synth=$build/samples/stereocast-synth
enc=$build/encoder/stereocast-enc
dec=$build/decoder/stereocast-dec
inspect=$build/bitstream/tools/stereocast-inspect
mux=$build/bitstream/tools/stereocast-mux

"$synth" sequence --scene boxes --frames 20 --size 321x181 -o "$work/s" > /dev/null 2>&1 ||
  { echo "synth failed"; exit 1; }
s=$work/s
inputs=(--left "$s/left_%04d.png" --right "$s/right_%04d.png" --delta-left "$s/left_delta_%04d.exr"
        --delta-right "$s/right_delta_%04d.exr" --rig "$s/rig.json")
check "a video-profile stream" 0 "" "$enc" "${inputs[@]}" --video-preset ultrafast --quality 30 --gop 0.4 -o "$work/p.scast"
"$inspect" --log "$work/p.scast" > "$work/p.log"

for ext in ts mkv mp4; do
  check "stereocast-mux .scast -> .$ext" 0 "" "$mux" "$work/p.scast" "$work/p.$ext"
  check "stereocast-mux .$ext -> .scast" 0 "" "$mux" "$work/p.$ext" "$work/back_$ext.scast"
  cmp -s "$work/p.scast" "$work/back_$ext.scast" && pass ".scast -> .$ext -> .scast is byte-identical" ||
    fail ".scast -> .$ext -> .scast differs"
  "$inspect" --log "$work/p.$ext" > "$work/$ext.log"
  cmp -s "$work/p.log" "$work/$ext.log" && pass ".$ext: every decoded plane's CRC as the .scast's" ||
    fail ".$ext: --log differs from the .scast's"
  probe=$(ffprobe -v error -select_streams v -show_entries stream=codec_name,width,height \
          -of csv=p=0 "$work/p.$ext" < /dev/null | awk NF | sort -u)
  [ "$probe" = "hevc,322,182" ] && pass "ffprobe sees one HEVC track in .$ext: $probe" ||
    fail "ffprobe on .$ext: '$probe'"
  # The player's pictures are the receiver's base view (spec/bitstream.md §13.8).
  "$inspect" --extract-base-view "$work/base_$ext.hevc" "$work/p.scast" > /dev/null
  a=$(ffmpeg -loglevel error -i "$work/p.$ext" -map 0:v:0 -f rawvideo -pix_fmt yuv420p - < /dev/null | md5sum)
  b=$(ffmpeg -loglevel error -i "$work/base_$ext.hevc" -f rawvideo -pix_fmt yuv420p - < /dev/null | md5sum)
  [ "$a" = "$b" ] && [ -n "$a" ] && pass ".$ext: ffmpeg's pictures are the base view's" ||
    fail ".$ext: ffmpeg's pictures differ from the base view's"
done
data=$(ffprobe -v error -show_entries stream=codec_type -of csv=p=0 "$work/p.ts" < /dev/null | awk NF | sort -u | tr '\n' ' ')
[ "$data" = "data video " ] && pass "the TS has a video and a data stream" || fail "TS streams: '$data'"

check "stereocast-enc -o out.ts" 0 "" "$enc" "${inputs[@]}" --video-preset ultrafast --quality 30 --gop 0.4 -o "$work/e.ts"
check "stereocast-enc --container mkv" 0 "" "$enc" "${inputs[@]}" --video-preset ultrafast --quality 30 --gop 0.4 --container mkv -o "$work/e.bin"
"$mux" "$work/e.ts" "$work/e_ts.scast" > /dev/null && "$mux" "$work/e.bin" "$work/e_mkv.scast" > /dev/null
cmp -s "$work/p.scast" "$work/e_ts.scast" && cmp -s "$work/p.scast" "$work/e_mkv.scast" &&
  pass "the encoder's .ts and .mkv carry the stream it writes to .scast" || fail "the encoder's containers differ"
check "stereocast-dec reads .scast" 0 "" "$dec" "$work/p.scast" --cameras "$s/rig.json" -o "$work/v_scast"
check "stereocast-dec reads .mkv" 0 "" "$dec" "$work/p.mkv" --cameras "$s/rig.json" -o "$work/v_mkv"
check "stereocast-dec reads .ts from standard input" 0 "" bash -c "'$dec' - --cameras '$s/rig.json' -o '$work/v_ts' < '$work/p.ts'"
diff -rq "$work/v_scast" "$work/v_mkv" > /dev/null && diff -rq "$work/v_scast" "$work/v_ts" > /dev/null &&
  [ -s "$work/v_ts/left_000019.png" ] && pass "the views from .ts and .mkv are the .scast's, bit for bit" ||
  fail "the views from containers differ"

"$enc" "${inputs[@]}" --frames 3 -o "$work/intra.scast" > /dev/null 2>&1
check "an intra stream into TS" 0 "" "$mux" "$work/intra.scast" "$work/intra.ts"
"$mux" "$work/intra.ts" "$work/intra_back.scast" > /dev/null
cmp -s "$work/intra.scast" "$work/intra_back.scast" && pass "intra .scast -> .ts -> .scast is byte-identical" ||
  fail "intra round trip differs"
check "an intra stream into Matroska" 2 "no HEVC base view.*MPEG-TS" "$mux" "$work/intra.scast" "$work/intra.mkv"

# Containers without stereocast data: the base view alone is an ordinary video.
"$inspect" --extract-base-view "$work/plain.mkv" "$work/p.scast" > /dev/null
"$inspect" --extract-base-view "$work/plain.ts" "$work/p.scast" > /dev/null
check "a Matroska file without stereocast data" 2 "without stereocast data" "$dec" "$work/plain.mkv" --cameras "$s/rig.json" -o "$work/x"
check "a TS without stereocast data" 2 "without stereocast data" "$mux" "$work/plain.ts" "$work/x.scast"
check "inspect: a TS without stereocast data" 2 "without stereocast data" "$inspect" "$work/plain.ts"
# A TS cut inside a packet: the units before it decode, the cut one is reported.
head -c 50000 "$work/p.ts" > "$work/cut.ts"
check "a TS cut mid-packet: --check" 1 "truncated" "$inspect" --check "$work/cut.ts"
check "a TS cut mid-packet: stereocast-dec" 3 "cut inside a TS packet" "$dec" "$work/cut.ts" --cameras "$s/rig.json" -o "$work/cut"
exists "the units before the cut" "$work/cut/left_000000.png"
head -c 100 "$work/p.ts" > "$work/tiny.ts"
check "a TS of less than a packet" 2 "not a stereocast stream" "$dec" "$work/tiny.ts" --cameras "$s/rig.json" -o "$work/x"
check "an unknown output extension" 1 "\.ts, \.mkv or \.mp4" "$mux" "$work/p.scast" "$work/p.avi"
check "--container unknown" 1 "--container" "$enc" "${inputs[@]}" --quality 30 --container avi -o "$work/x.avi"
finish
