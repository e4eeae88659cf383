#!/usr/bin/env bash
# Video codec comparison for the video profile (docs/codec_choice.md): HEVC (x265, decoded by
# libavcodec's hevc decoder) against AV1 (SVT-AV1, decoded by dav1d through libavcodec) on a
# photo-textured synthetic 1080p sequence, for the texture (8-bit 4:2:0) and for δ (10-bit
# luma, δ mapped linearly between its near/far bounds to codes 0..1023).
#
#   tests/eval/codec_comparison.sh [WORK_DIR]      (default out/codec_comparison)
#
# Environment: FRAMES (default 30), BUILD (default build-codec: a build tree holding
# samples/stereocast-synth; built if absent), DATA (default ../shared/data), REPS (timing
# repetitions, default 3).  Takes several minutes on two cores; not run by .ci/run.  Skips
# (exit 0) when a tool or the photographs are missing.  Writes WORK_DIR/results.md.
set -euo pipefail
cd "$(dirname "$0")/../.."

work=${1:-out/codec_comparison}
frames=${FRAMES:-30}
build=${BUILD:-build-codec}
data=${DATA:-../shared/data}
reps=${REPS:-3}
W=1920 H=1080 fps=25 gop=25

skip() { echo "codec_comparison: $*, skipped"; exit 0; }
for t in ffmpeg ffprobe x265 SvtAv1EncApp oiiotool python3 cmake; do
  command -v "$t" > /dev/null || skip "$t not found (apt-get install ffmpeg x265 svt-av1 openimageio-tools)"
done
decoders=$(ffmpeg -hide_banner -decoders 2> /dev/null)
[[ $decoders == *" libdav1d "* ]] || skip "ffmpeg without libdav1d"
[[ $decoders == *" hevc "* ]] || skip "ffmpeg without its hevc decoder"
photo1=$data/middlebury2003/cones/im2.png photo2=$data/tsukuba/view1.png
[[ -f $photo1 && -f $photo2 ]] || skip "$data photographs not found"

synth=$build/samples/stereocast-synth
if [[ ! -x $synth ]]; then
  cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release > /dev/null
  cmake --build "$build" -j2 --target stereocast-synth > /dev/null
fi

mkdir -p "$work"
seq=$work/seq
if [[ ! -f $seq/left_delta_$(printf %04d $((frames - 1))).exr ]]; then
  "$synth" sequence --scene photo --texture-image "$photo1" "$photo2" --frames "$frames" \
    --size ${W}x$H --fps $fps -o "$seq"
fi

now() { date +%s.%N; }
median() { printf '%s\n' "$@" | sort -g | awk '{v[NR]=$1} END {print v[int((NR+1)/2)]}'; }

# --- helpers in Python (standard library only) --------------------------------------------
py=$work/helpers.py
cat > "$py" << 'PY'
import array, math, struct, sys

def pack(args):        # pack GRAY10 YUV420P10 W H: the codes (gray10le) again as 4:2:0 10-bit
    gray, yuv, w, h = args[0], args[1], int(args[2]), int(args[3])
    chroma = array.array('H', [512]) * (2 * (w // 2) * (h // 2))   # dummy chroma, mid-grey
    if sys.byteorder != 'little': chroma.byteswap()
    with open(gray, 'rb') as g, open(yuv, 'wb') as y:
        while True:
            frame = g.read(2 * w * h)
            if not frame: break
            a = array.array('H'); a.frombytes(frame)
            if sys.byteorder != 'little': a.byteswap()
            assert len(a) == w * h and max(a) <= 1023
            y.write(frame); y.write(chroma.tobytes())

def derr(args):        # derr SRC DEC W H FRAMES DEC_FRAME_SAMPLES DISPARITY_PER_CODE
    src, dec = open(args[0], 'rb'), open(args[1], 'rb')
    n, frames, dstride, dpc = int(args[2]) * int(args[3]), int(args[4]), int(args[5]), float(args[6])
    total = sq = 0; mx = 0
    for _ in range(frames):
        a = array.array('H'); a.frombytes(src.read(2 * n))
        b = array.array('H'); b.frombytes(dec.read(2 * dstride)); del b[n:]
        d = array.array('l', map(int.__sub__, a, b))
        ad = list(map(abs, d))
        total += sum(ad); sq += sum(map(int.__mul__, d, d)); mx = max(mx, max(ad))
    count = n * frames
    mse = sq / count
    psnr = float('inf') if mse == 0 else 10 * math.log10(1023 ** 2 / mse)
    mean = total / count
    print(f"{psnr:.2f} {mean:.3f} {mx} {mean * dpc:.3f} {mx * dpc:.2f}")

{'pack': pack, 'derr': derr}[sys.argv[1]](sys.argv[2:])
PY

# --- inputs ----------------------------------------------------------------------------------
tex=$work/tex_yuv420p.yuv
if [[ ! -s $tex ]]; then
  ffmpeg -hide_banner -loglevel error -y -framerate $fps -i "$seq/left_%04d.png" -frames:v "$frames" \
    -vf scale=out_color_matrix=bt709:out_range=tv:flags=accurate_rnd -pix_fmt yuv420p -f rawvideo "$tex"
fi

# δ bounds over the clip (one random-access period's worth; MIV carries them per period).
read -r dmin dmax < <(for ((i = 0; i < frames; i++)); do
    oiiotool --stats "$seq/left_delta_$(printf %04d $i).exr"; done |
  awk '/Stats Min/ {if (mn == "" || $3 < mn) mn = $3} /Stats Max/ {if (mx == "" || $3 > mx) mx = $3}
       END {print mn, mx}')
# Disparity between the rig's cameras per δ unit: f·|baseline| (δ = 1/Z, rectified pair).
dpd=$(python3 -c "
import json; r = json.load(open('$seq/rig.json'))['cameras']
import math; b = math.dist(r[0]['C'], r[1]['C']); print(r[0]['K'][0][0] * b)")
dpc=$(python3 -c "print(($dmax - $dmin) * $dpd / 1023)")
gray=$work/delta_gray10le.yuv d420=$work/delta_yuv420p10le.yuv
if [[ ! -s $gray ]]; then
  scale=$(python3 -c "print(1023 / ($dmax - $dmin) / 65535)")
  mkdir -p "$work/codes"
  for ((i = 0; i < frames; i++)); do
    # code = round((δ - near) · 1023 / (far - near)); OIIO stores round(v · 65535) in uint16.
    oiiotool "$seq/left_delta_$(printf %04d $i).exr" --subc "$dmin" --mulc "$scale" \
      --clamp:min=0:max="$(python3 -c "print(1023 / 65535)")" -d uint16 --compression none \
      -o "$work/codes/$(printf %04d $i).tif"
  done
  # 16-bit grey TIFF to raw little-endian 16-bit words: the codes, laid out as gray10le.
  ffmpeg -hide_banner -loglevel error -y -i "$work/codes/%04d.tif" -frames:v "$frames" \
    -f rawvideo -pix_fmt gray16le "$gray"
  python3 "$py" pack "$gray" "$d420" $W $H
  rm -r "$work/codes"
fi

# --- encoders --------------------------------------------------------------------------------
# Both: constant quality, closed GOP with a random-access point every second (25 frames),
# tuned for PSNR, two threads.
enc_x265() {  # enc_x265 OUT INPUT KIND(tex|delta) CRF PRESET
  local extra=()
  [[ $3 == delta ]] && extra=(--input-csp i400 --input-depth 10 --output-depth 10)
  x265 --input "$2" --input-res ${W}x$H --fps $fps --frames "$frames" "${extra[@]}" \
    --preset "$5" --tune psnr --crf "$4" --keyint $gop --min-keyint $gop --no-open-gop \
    --no-scenecut --pools 2 --log-level error --no-progress -o "$1"
}
enc_svt() {   # enc_svt OUT INPUT KIND(tex|delta) CRF PRESET
  local depth=8
  [[ $3 == delta ]] && depth=10
  SvtAv1EncApp -i "$2" -w $W -h $H --fps $fps -n "$frames" --input-depth $depth \
    --preset "$5" --crf "$4" --keyint $gop --irefresh-type 2 --lp 2 -b "$1" > /dev/null 2>&1
}
decoder_of() { [[ $1 == *.hevc ]] && echo hevc || echo libdav1d; }
decode() {    # decode IN OUT: native pixel format, raw
  ffmpeg -hide_banner -loglevel error -y -threads 2 -c:v "$(decoder_of "$1")" -i "$1" \
    -f rawvideo "$2"
}
rate_mbps() { python3 -c "print(f'{$(stat -c %s "$1") * 8 * $fps / $frames / 1e6:.3f}')"; }

results=$work/results.md
{
  echo "# Codec comparison (stereocast photo scene, ${W}x$H, $frames frames at $fps fps)"
  echo
  echo "x265 $(x265 --version 2>&1 | sed -n 's/.*encoder version \([^ ]*\).*/\1/p'), $(SvtAv1EncApp --version 2>&1 | head -1), $(ffmpeg -version | head -1 | cut -d' ' -f1-3)."
  echo "δ bounds over the clip: near/far δ $dmin .. $dmax; one 10-bit code = $dpc px of disparity."
  echo
} > "$results"

# --- rate against plane quality --------------------------------------------------------------
x265_preset=medium svt_preset=8
declare -A crfs=([x265_tex]="22 27 32 37" [svt_tex]="28 36 44 52"
                 [x265_delta]="14 22 30 38" [svt_delta]="20 30 40 50")
{
  echo "## Texture (left view, 8-bit 4:2:0): rate against decoded-plane PSNR"
  echo
  echo "| codec | preset | CRF | Mbit/s | bits/pixel | PSNR Y dB | PSNR U dB | PSNR V dB | encode s |"
  echo "|---|---|---|---|---|---|---|---|---|"
} >> "$results"
for codec in x265 svt; do
  preset=$x265_preset ext=hevc
  [[ $codec == svt ]] && preset=$svt_preset ext=ivf
  for crf in ${crfs[${codec}_tex]}; do
    out=$work/tex_${codec}_$crf.$ext
    t0=$(now); enc_$codec "$out" "$tex" tex "$crf" "$preset"; t1=$(now)
    decode "$out" "$work/dec.yuv"
    psnr=$(ffmpeg -hide_banner -f rawvideo -pix_fmt yuv420p -s ${W}x$H -i "$work/dec.yuv" \
      -f rawvideo -pix_fmt yuv420p -s ${W}x$H -i "$tex" -lavfi psnr -f null - 2>&1 |
      sed -n 's/.*PSNR y:\([0-9.inf]*\) u:\([0-9.inf]*\) v:\([0-9.inf]*\).*/\1 | \2 | \3/p')
    bpp=$(python3 -c "print(f'{$(stat -c %s "$out") * 8 / ($W * $H * $frames):.4f}')")
    echo "| $codec | $preset | $crf | $(rate_mbps "$out") | $bpp | $psnr | $(printf %.1f "$(echo "$t1 - $t0" | bc)") |" >> "$results"
  done
done

{
  echo
  echo "## δ (left view, 10-bit codes; x265 4:0:0, SVT-AV1 4:2:0 with mid-grey dummy chroma)"
  echo
  echo "Error against the 10-bit source codes (the mapping's own rounding, ±0.5 code, comes on top)."
  echo
  echo "| codec | preset | CRF | Mbit/s | PSNR (codes) dB | mean abs error (codes) | max abs error (codes) | mean abs error (px disparity) | max abs error (px disparity) |"
  echo "|---|---|---|---|---|---|---|---|---|"
} >> "$results"
for codec in x265 svt; do
  preset=$x265_preset ext=hevc input=$gray stride=$((W * H))
  [[ $codec == svt ]] && preset=$svt_preset ext=ivf input=$d420 stride=$((W * H * 3 / 2))
  for crf in ${crfs[${codec}_delta]}; do
    out=$work/delta_${codec}_$crf.$ext
    enc_$codec "$out" "$input" delta "$crf" "$preset"
    decode "$out" "$work/dec.yuv"
    read -r p mean mx mpx xpx < <(python3 "$py" derr "$gray" "$work/dec.yuv" $W $H "$frames" "$stride" "$dpc")
    echo "| $codec | $preset | $crf | $(rate_mbps "$out") | $p | $mean | $mx | $mpx | $xpx |" >> "$results"
  done
done

# --- decode time (2 threads) -----------------------------------------------------------------
{
  echo
  echo "## Decode time, 1080p, ffmpeg -threads 2 -f null (median of $reps)"
  echo
  echo "| stream | decoder | Mbit/s | ms for $frames frames | frames/s |"
  echo "|---|---|---|---|---|"
} >> "$results"
for s in tex_x265_27.hevc tex_svt_36.ivf delta_x265_22.hevc delta_svt_30.ivf; do
  f=$work/$s; ts=()
  for ((r = 0; r < reps; r++)); do
    t0=$(now)
    ffmpeg -hide_banner -loglevel error -threads 2 -c:v "$(decoder_of "$f")" -i "$f" -f null -
    t1=$(now); ts+=("$(echo "$t1 - $t0" | bc)")
  done
  m=$(median "${ts[@]}")
  echo "| $s | $(decoder_of "$f") | $(rate_mbps "$f") | $(printf %.0f "$(echo "$m * 1000" | bc)") | $(printf %.1f "$(echo "$frames / $m" | bc -l)") |" >> "$results"
done

# --- encode speed ----------------------------------------------------------------------------
{
  echo
  echo "## Encode speed, texture, 2 threads (median of $reps)"
  echo
  echo "| encoder | preset | CRF | Mbit/s | PSNR Y dB | frames/s |"
  echo "|---|---|---|---|---|---|"
} >> "$results"
for spec in "x265 medium 27" "x265 veryfast 27" "x265 ultrafast 27" "svt 8 36" "svt 10 36" "svt 12 36"; do
  read -r codec preset crf <<< "$spec"
  ext=hevc; [[ $codec == svt ]] && ext=ivf
  out=$work/speed.$ext; ts=()
  for ((r = 0; r < reps; r++)); do
    t0=$(now); enc_$codec "$out" "$tex" tex "$crf" "$preset"; t1=$(now)
    ts+=("$(echo "$t1 - $t0" | bc)")
  done
  m=$(median "${ts[@]}")
  decode "$out" "$work/dec.yuv"
  py_=$(ffmpeg -hide_banner -f rawvideo -pix_fmt yuv420p -s ${W}x$H -i "$work/dec.yuv" \
    -f rawvideo -pix_fmt yuv420p -s ${W}x$H -i "$tex" -lavfi psnr -f null - 2>&1 |
    sed -n 's/.*PSNR y:\([0-9.inf]*\).*/\1/p')
  echo "| $codec | $preset | $crf | $(rate_mbps "$out") | $py_ | $(printf %.1f "$(echo "$frames / $m" | bc -l)") |" >> "$results"
done

# --- MPEG-TS ---------------------------------------------------------------------------------
{
  echo
  echo "## MPEG-TS: ffmpeg -i STREAM -c copy out.ts"
  echo
} >> "$results"
# The raw .hevc / .ivf as written above, then the same content encoded by FFmpeg's own
# libx265 / libsvtav1 wrappers into Matroska (which carries timestamps) and remuxed.
ts_try() {  # ts_try LABEL INPUT
  local ts=$work/try.ts log rc probe back
  rm -f "$ts"
  if log=$(ffmpeg -hide_banner -loglevel warning -y -i "$2" -c copy "$ts" 2>&1); then rc=0; else rc=$?; fi
  probe=$(ffprobe -v error -show_entries stream=codec_type,codec_name -of compact=p=0:nk=0 "$ts" 2>&1 |
    head -1 || true)
  back=$(ffmpeg -hide_banner -loglevel error -i "$ts" -f null - 2>&1 | head -1 || true)
  echo "- $1: exit $rc${log:+; ffmpeg: \"$(echo "$log" | tr '\n' ' ' | cut -c1-240)\"}; ffprobe of the .ts: ${probe:-nothing}; decoding the .ts: ${back:-no error}" >> "$results"
}
ts_try "raw HEVC \`tex_x265_27.hevc\`" "$work/tex_x265_27.hevc"
ts_try "AV1 in IVF \`tex_svt_36.ivf\`" "$work/tex_svt_36.ivf"
ffmpeg -hide_banner -loglevel error -y -f rawvideo -pix_fmt yuv420p -s ${W}x$H -r $fps -i "$tex" \
  -c:v libx265 -preset medium -crf 27 -x265-params log-level=error "$work/try_hevc.mkv"
ffmpeg -hide_banner -loglevel error -y -f rawvideo -pix_fmt yuv420p -s ${W}x$H -r $fps -i "$tex" \
  -c:v libsvtav1 -preset 8 -crf 36 "$work/try_av1.mkv" 2> /dev/null
ts_try "HEVC in Matroska (ffmpeg -c:v libx265)" "$work/try_hevc.mkv"
ts_try "AV1 in Matroska (ffmpeg -c:v libsvtav1)" "$work/try_av1.mkv"
rm -f "$work/try.ts" "$work/try_hevc.mkv" "$work/try_av1.mkv"

rm -f "$work/dec.yuv" "$work/speed.hevc" "$work/speed.ivf"
cat "$results"
