#!/usr/bin/env bash
# What a careless or hostile user does to the tools (issue "Hardening"): each case must end
# in a clear message and the documented exit code, never a crash, a hang, gigabytes of memory,
# or a success that lost data. Run by ctest as cli.hostile.
# Usage: hostile.sh BUILD_DIR SOURCE_DIR
set -u
build=$1
source=$2
# 2 GiB and 60 s: every case here should end in well under a second.
CHECK_MEMORY_KB=2097152 CHECK_SECONDS=60
source "$(dirname "$0")/lib.sh"

synth=$build/samples/stereocast-synth
enc=$build/encoder/stereocast-enc
inspect=$build/bitstream/tools/stereocast-inspect
dec=$build/decoder/stereocast-dec
"$synth" pair --scene slanted --size 160x120 -o "$work/p" > /dev/null 2>&1 || { echo "synth failed"; exit 1; }
p=$work/p
"$enc" --left "$p/left.png" --right "$p/right.png" --rig "$p/rig.json" \
  --delta-left "$p/left_delta.exr" --delta-right "$p/right_delta.exr" -o "$work/s.scast" > /dev/null 2>&1
cat > "$work/cams.json" <<'JSON'
{"cameras": [{"name": "middle", "width": 160, "height": 120,
  "K": [[160, 0, 79.5], [0, 160, 59.5], [0, 0, 1]], "R": [[1, 0, 0], [0, 1, 0], [0, 0, 1]],
  "C": [0.5, 0, 0]}]}
JSON

echo "# file patterns are never printf formats"
check "%s%s in a pattern" 1 "file pattern .*%s%s" "$enc" --left "$work/seq/left_%s%s.png" -o "$work/x.scast"
check "%n in a pattern" 1 "file pattern" "$enc" --left "$work/left_%n.png" -o "$work/x.scast"
check "%999999999d in a pattern" 1 "file pattern" "$enc" --left "$work/l_%999999999d.png" -o "$work/x.scast"
long=$(printf 'a%.0s' $(seq 300))
check "a 300-character file name" 2 "too long" "$enc" --left "$work/${long}_%04d.png" -o "$work/x.scast"
cp "$p/left.png" "$work/50%_left.png"
check "a name holding % written %%" 0 "" "$enc" --left "$work/50%%_left.png" --right "$p/right.png" -o "$work/pct.scast"
mkdir -p "$work/seq"
for i in 0 1; do cp "$p/left.png" "$work/seq/l_000$i.png"; cp "$p/right.png" "$work/seq/r_000$i.png"; done
check "a numbered sequence" 0 "" "$enc" --left "$work/seq/l_%04d.png" --right "$work/seq/r_%04d.png" -o "$work/seq.scast"

echo "# sizes"
convert -size 1x1 xc:red "$work/1x1.png"; convert -size 2x2 xc:red "$work/2x2.png"
convert -size 1x40 xc:red "$work/1x40.png"; convert -size 40x1 xc:red "$work/40x1.png"
for img in 1x1 2x2 1x40 40x1; do
  check "a $img pair" 3 "at least 16x16" "$enc" --left "$work/$img.png" --right "$work/$img.png" -o "$work/x.scast"
done
python3 - "$work/huge.png" <<'PY'
import struct, sys, zlib
def chunk(t, d): return struct.pack('>I', len(d)) + t + d + struct.pack('>I', zlib.crc32(t + d))
ihdr = struct.pack('>IIBBBBB', 20000, 20000, 8, 2, 0, 0, 0)
open(sys.argv[1], 'wb').write(b'\x89PNG\r\n\x1a\n' + chunk(b'IHDR', ihdr) + chunk(b'IDAT', zlib.compress(b'')) + chunk(b'IEND', b''))
PY
check "a 70-byte PNG declaring 20000x20000" 2 "limit_exceeded.*20000x20000" "$enc" --left "$work/huge.png" --right "$work/huge.png" -o "$work/x.scast"

echo "# directories, devices, endless input"
check "a directory as the left image" 2 "is a directory" "$enc" --left "$work" --right "$p/right.png" -o "$work/x.scast"
check "/dev/zero as the left image" 2 "not a regular file" "$enc" --left /dev/zero --right "$p/right.png" -o "$work/x.scast"
check "a directory as the stream (dec)" 2 "is a directory" "$dec" "$work" --cameras "$work/cams.json" -o "$work/o"
check "/dev/zero as the stream (dec)" 2 "not a regular file" "$dec" /dev/zero --cameras "$work/cams.json" -o "$work/o"
check "a directory as the stream (inspect)" 2 "is a directory" "$inspect" --check "$work"
check "/dev/zero as the camera file" 2 "not a regular file" "$dec" "$work/s.scast" --cameras /dev/zero -o "$work/o"
check "a directory as the rig" 2 "is a directory" "$enc" --left "$p/left.png" --right "$p/right.png" --rig "$work" -o "$work/x.scast"
# Endless input on standard input: the signature is checked from the first bytes.
check "endless zeros on standard input (dec)" 2 "signature" bash -c "head -c 100000000000 /dev/zero | '$dec' - --cameras '$work/cams.json' -o '$work/o'"

echo "# outputs never destroy inputs or each other"
cp "$p/left.png" "$work/keep.png"; before=$(md5sum < "$work/keep.png")
check "-o naming the left input" 1 "would be overwritten" "$enc" --left "$work/keep.png" --right "$p/right.png" -o "$work/keep.png"
[ "$(md5sum < "$work/keep.png")" = "$before" ] && pass "the input is untouched" || fail "the input was overwritten"
mkdir -p "$work/dump" && cp "$p/left_delta.exr" "$work/dump/left.exr"
check "--dump-delta over a --delta-left input" 1 "would be overwritten" "$enc" --left "$p/left.png" \
  --right "$p/right.png" --rig "$p/rig.json" --delta-left "$work/dump/left.exr" \
  --delta-right "$p/right_delta.exr" --dump-delta "$work/dump" -o "$work/x.scast"
"$enc" --left "$p/left.png" --right "$p/right.png" -o - > "$work/stdout.scast" 2> "$work/err.txt"
if "$inspect" --check "$work/stdout.scast" > /dev/null 2>&1 && grep -q "unit(s)" "$work/err.txt"; then
  pass "-o - : a valid stream on stdout, the summary on stderr"
else
  fail "-o - : the stream on stdout is not valid"
fi
check "--holes naming the output folder" 1 "would replace" "$dec" "$work/s.scast" --cameras "$work/cams.json" -o "$work/o2" --holes "$work/o2"
mkdir -p "$work/full"; ln -s /dev/full "$work/full/middle.png"
check "a full disk under the decoder's output" 5 "disk full" "$dec" "$work/s.scast" --cameras "$work/cams.json" -o "$work/full"

echo "# damaged inputs"
convert -size 64x48 gradient:red-blue "$work/whole.jpg"
head -c $(( $(stat -c %s "$work/whole.jpg") * 2 / 3 )) "$work/whole.jpg" > "$work/cut.jpg"
check "a truncated JPEG" 2 "truncated" "$enc" --left "$work/cut.jpg" --right "$work/whole.jpg" -o "$work/x.scast"
cat "$work/s.scast" "$work/seq.scast" > "$work/two.scast"
check "two streams one after the other decode as both" 0 "" "$dec" "$work/two.scast" --cameras "$work/cams.json" -o "$work/two"
n=$(ls "$work/two" | wc -l)
[ "$n" -eq 3 ] && pass "cat a b: 3 units, 3 images named by position" || fail "cat a b: $n images, expected 3"

oiiotool "$p/left_delta.exr" --fill:color=1000000 1x1+0+0 -o "$work/stray_delta.exr"
check "one stray δ sample that coarsens the plane is reported" 0 "warning: .*coarser than" \
  "$enc" --left "$p/left.png" --right "$p/right.png" --rig "$p/rig.json" \
  --delta-left "$work/stray_delta.exr" --delta-right "$p/right_delta.exr" -o "$work/stray.scast"

echo "# unclear numbers"
check "--fps nan" 1 "fps" "$enc" --left "$p/left.png" --right "$p/right.png" --fps nan -o "$work/x.scast"
check "--delta-precision nan" 1 "delta-precision" "$enc" --left "$p/left.png" --right "$p/right.png" --delta-precision nan -o "$work/x.scast"
check "--delta-precision 1e300" 1 "delta-precision" "$enc" --left "$p/left.png" --right "$p/right.png" --delta-precision 1e300 -o "$work/x.scast"
check "--predict-ms nan" 1 "predict-ms" "$dec" "$work/s.scast" --display "$source/samples/displays/desktop_preview.json" --track "$source/samples/tracks/sway.csv" --predict-ms nan -o "$work/o"
cat > "$work/away.json" <<'JSON'
{"cameras": [{"name": "away", "width": 160, "height": 120,
  "K": [[160, 0, 79.5], [0, 160, 59.5], [0, 0, 1]], "R": [[-1, 0, 0], [0, 1, 0], [0, 0, -1]],
  "C": [0.5, 0, 0]}]}
JSON
check "a camera that sees nothing" 4 "sees nothing" "$dec" "$work/s.scast" --cameras "$work/away.json" -o "$work/away"

finish
