#!/usr/bin/env bash
# stereocast-dec for displays with many views and for head-mounted displays (spec/quilt.md,
# spec/track.md "HMD tracks"): a quilt's size and tile order, an HMD track's eyes, and the
# clear errors for bad layouts, cones and HMD lines. Run by ctest as cli.multiview.
# Usage: multiview.sh BUILD_DIR
set -u
build=$1
source "$(dirname "$0")/lib.sh"

dec=$build/decoder/stereocast-dec
"$build/samples/stereocast-synth" pair --scene occluders --size 160x120 -o "$work/p" > /dev/null
p=$work/p
"$build/encoder/stereocast-enc" --left "$p/left.png" --right "$p/right.png" --rig "$p/rig.json" \
  --delta-left "$p/left_delta.exr" --delta-right "$p/right_delta.exr" -o "$work/s.scast" > /dev/null 2>&1
# A 0.56 x 0.32 m screen of 64x40 pixels centred on the tracker origin, the nominal eye at
# (0, 0, 0.6); the default IPD, 0.063 m.
cat > "$work/d.json" <<'JSON'
{"screen": {"origin": [-0.275625, 0.156, 0], "right": [1, 0, 0], "down": [0, -1, 0],
            "size_m": [0.56, 0.32], "resolution": [64, 40]}}
JSON
# pixels_differ A B: how many pixels of two images differ (ImageMagick).
pixels_differ() { compare -metric AE "$1" "$2" null: 2>&1 | cut -d' ' -f1; }
# same_image DESCRIPTION A B MAX: at most MAX pixels differ.
same_image() {
  local n
  n=$(pixels_differ "$2" "$3")
  if [ "$n" -le "$4" ] 2> /dev/null; then pass "$1 ($n pixels differ)"; else fail "$1: $n pixels differ"; fi
}

echo "# a 3x2 quilt over a 30 degree cone"
check "quilt renders" 0 "" "$dec" "$work/s.scast" --display "$work/d.json" --quilt 3x2 \
  --view-cone 30 -o "$work/q"
quilt=$work/q/000000_qs3x2a1.6.png
exists "one quilt named in Looking Glass style" "$quilt"
size=$(identify -format %wx%h "$quilt" 2> /dev/null)
[ "$size" = 192x80 ] && pass "quilt is 3x2 tiles of 64x40" || fail "quilt is $size, expected 192x80"
# View 0 (bottom-left) is the eye at the cone's left edge, 0.6·tan(-15°) from the nominal eye;
# view 5 (top-right) the right edge. A head track whose left (right) eye stands there renders
# the same view: the eyes are the head -/+ IPD/2 along x.
x0=$(awk 'BEGIN { printf "%.17g", 0.6 * sin(-15 * atan2(0, -1) / 180) / cos(15 * atan2(0, -1) / 180) }')
awk -v x="$x0" 'BEGIN { printf "0 %.17g 0 0.6 1 0 0 0\n", x + 0.0315 }' > "$work/edge_left.csv"
awk -v x="$x0" 'BEGIN { printf "0 %.17g 0 0.6 1 0 0 0\n", -x - 0.0315 }' > "$work/edge_right.csv"
check "left edge by head track" 0 "" "$dec" "$work/s.scast" --display "$work/d.json" \
  --track "$work/edge_left.csv" -o "$work/edge_left"
check "right edge by head track" 0 "" "$dec" "$work/s.scast" --display "$work/d.json" \
  --track "$work/edge_right.csv" -o "$work/edge_right"
convert "$quilt" -crop 64x40+0+40 +repage "$work/tile0.png"
convert "$quilt" -crop 64x40+128+0 +repage "$work/tile5.png"
convert "$quilt" -crop 64x40+128+40 +repage "$work/tile2.png"
same_image "bottom-left tile is the cone's left edge" "$work/tile0.png" "$work/edge_left/000000_left.png" 0
same_image "top-right tile is the cone's right edge" "$work/tile5.png" "$work/edge_right/000000_right.png" 0
n=$(pixels_differ "$work/tile2.png" "$work/edge_left/000000_left.png")
[ "$n" -gt 100 ] && pass "bottom-right tile is another view ($n pixels differ)" || fail "tile 2 equals tile 0"

echo "# an HMD track: each eye's pose and field of view"
# Each eye looks along -z at the screen's frustum from where it stands, as an HMD would show
# the screen: the same rays as the display's off-axis view of that eye.
hmd_line() {  # T EYE X: the eye at (X, 0, 0.6), its field the screen's edges seen from there
  awk -v t="$1" -v eye="$2" -v x="$3" 'BEGIN {
    printf "%s, %s, %.17g, 0, 0.6, 0, 0, 0, 1, %.17g, %.17g, %.17g, %.17g\n", t, eye, x,
      atan2(-0.28 - x, 0.6), atan2(0.28 - x, 0.6), atan2(0.16, 0.6), atan2(-0.16, 0.6) }'
}
{ echo "t,eye,px,py,pz,qx,qy,qz,qw,angle_left,angle_right,angle_up,angle_down"
  hmd_line 0 left -0.0315; hmd_line 0 right 0.0315
  hmd_line 0.5 right 0.0815; hmd_line 0.5 left 0.0185; } > "$work/hmd.csv"
printf '0 0 0 0.6 1 0 0 0\n0.5 0.05 0 0.6 1 0 0 0\n' > "$work/head.csv"
check "HMD track renders" 0 "" "$dec" "$work/s.scast" --display "$work/d.json" \
  --track "$work/hmd.csv" -o "$work/hmd"
check "head track renders" 0 "" "$dec" "$work/s.scast" --display "$work/d.json" \
  --track "$work/head.csv" -o "$work/head"
exists "an image per eye and time" "$work/hmd/000000_left.png" "$work/hmd/000000_right.png" \
  "$work/hmd/000001_left.png" "$work/hmd/000001_right.png"
size=$(identify -format %wx%h "$work/hmd/000001_right.png" 2> /dev/null)
[ "$size" = 64x40 ] && pass "HMD eyes at the display's resolution" || fail "HMD eye is $size"
# P equal up to scale: the same views but for rounding at a few pixel edges.
for f in 000000_left 000000_right 000001_left 000001_right; do
  same_image "HMD $f is the screen's off-axis view" "$work/hmd/$f.png" "$work/head/$f.png" 8
done
check "HMD track side by side" 0 "" "$dec" "$work/s.scast" --display "$work/d.json" \
  --track "$work/hmd.csv" --layout side-by-side -o "$work/hmd_sbs"
size=$(identify -format %wx%h "$work/hmd_sbs/000001.png" 2> /dev/null)
[ "$size" = 128x40 ] && pass "HMD side by side is 128x40" || fail "HMD side by side is $size"

echo "# bad layouts, cones and HMD lines: clear errors, documented exit codes"
q=(--display "$work/d.json" -o "$work/bad")
check "0x0 quilt" 1 "--quilt '0x0': expected COLSxROWS" "$dec" "$work/s.scast" "${q[@]}" --quilt 0x0
check "quilt without rows" 1 "expected COLSxROWS" "$dec" "$work/s.scast" "${q[@]}" --quilt 5
check "quilt of 300 views" 1 "holds 300 views" "$dec" "$work/s.scast" "${q[@]}" --quilt 20x15
check "view cone of 200 degrees" 1 "view cone 200.* at most 120" "$dec" "$work/s.scast" "${q[@]}" \
  --quilt 2x2 --view-cone 200
check "negative view cone" 1 "view cone" "$dec" "$work/s.scast" "${q[@]}" --quilt 2x2 --view-cone -5
check "view cone nan" 1 "" "$dec" "$work/s.scast" "${q[@]}" --quilt 2x2 --view-cone nan
check "view cone without quilt" 1 "view-cone" "$dec" "$work/s.scast" "${q[@]}" --view-cone 30 \
  --track "$work/head.csv"
check "quilt and track" 1 "" "$dec" "$work/s.scast" "${q[@]}" --quilt 2x2 --track "$work/head.csv"
sed 's/"resolution": \[64, 40\]/"resolution": [3840, 2160]/' "$work/d.json" > "$work/uhd.json"
check "quilt beyond the limits" 1 "uhd.json: a 5x9 quilt of 3840x2160 views is 19200x19440" \
  "$dec" "$work/s.scast" --display "$work/uhd.json" --quilt 5x9 -o "$work/bad"
{ hmd_line 0 left 0; echo "0, right, 0, 0, 0.6, 0, 0, 0, 1, -0.4, 0.4, 0.3"; } > "$work/short.csv"
check "HMD line of 12 columns" 2 "short.csv:2: expected 13 columns" "$dec" "$work/s.scast" \
  "${q[@]}" --track "$work/short.csv"
{ hmd_line 0 left 0; hmd_line 0 centre 0; } > "$work/centre.csv"
check "HMD eye 'centre'" 2 "centre.csv:2: column 2 \(eye\) is 'centre'" "$dec" "$work/s.scast" \
  "${q[@]}" --track "$work/centre.csv"
{ hmd_line 0 left 0; hmd_line 0 right 0; hmd_line 0.1 left 0; hmd_line 0.2 left 0
  hmd_line 0.2 right 0; } > "$work/missing.csv"
check "HMD time without its right eye" 2 "missing.csv:3: t = 0.100000 s has a left eye but no right eye" \
  "$dec" "$work/s.scast" "${q[@]}" --track "$work/missing.csv"
{ hmd_line 0 left 0; echo "0, right, 0, 0, 0.6, 0, 0, 0, 1, 0.4, -0.4, 0.3, -0.3"; } > "$work/flipped.csv"
check "HMD field left of its right edge" 2 "angle_left .* must be less than angle_right" "$dec" \
  "$work/s.scast" "${q[@]}" --track "$work/flipped.csv"
{ hmd_line 0 left 0; echo "0, right, 0, 0, 0.6, 0, 0, 0, 1, -1.6, 0.4, 0.3, -0.3"; } > "$work/wide.csv"
check "HMD half-angle beyond pi/2" 2 "angle_left is -1.6.* within \(-pi/2, pi/2\)" "$dec" \
  "$work/s.scast" "${q[@]}" --track "$work/wide.csv"
finish
