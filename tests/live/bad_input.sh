#!/usr/bin/env bash
# Live input that goes wrong, on the loopback only: a URL that cannot be reached, a receiver
# started before its sender (a clean wait), a sender that never comes (--wait), a sender that
# stops (the receiver ends cleanly), stereocast-view watching live, a relay given bad arguments or a port in use. Clear
# messages and documented exit codes, never a crash. Run by ctest as live.bad_input.
# Usage: bad_input.sh BUILD_DIR
set -u
build=$1
source "$(dirname "$0")/../cli/lib.sh"
synth=$build/samples/stereocast-synth
enc=$build/encoder/stereocast-enc
dec=$build/decoder/stereocast-dec
relay=$build/bitstream/tools/stereocast-relay
"$synth" sequence --scene boxes --frames 20 --size 320x180 --fps 10 -o "$work/s" > /dev/null 2>&1 ||
  { echo "synth failed"; exit 1; }
s=$work/s
inputs=(--left "$s/left_%04d.png" --right "$s/right_%04d.png" --delta-left "$s/left_delta_%04d.exr"
        --delta-right "$s/right_delta_%04d.exr" --rig "$s/rig.json" --fps 10 --quality 30 --gop 0.5
        --video-preset ultrafast)
# One small camera in the real-time configuration: receivers that keep up on a loaded machine.
python3 - "$s/rig.json" "$work/eye.json" <<'PY'
import json, sys
c = json.load(open(sys.argv[1]))["cameras"][0]
k = 0.25
K = [[c["K"][0][0] * k, 0, (c["K"][0][2] + 0.5) * k - 0.5], [0, c["K"][1][1] * k, (c["K"][1][2] + 0.5) * k - 0.5], [0, 0, 1]]
json.dump({"cameras": [{"name": "eye", "width": 80, "height": 45, "C": c["C"], "K": K, "R": c["R"]}]}, open(sys.argv[2], "w"))
PY
read -r p1 p2 < <(python3 -c '
import socket
a, b = socket.socket(socket.AF_INET, socket.SOCK_DGRAM), socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
a.bind(("127.0.0.1", 0)); b.bind(("127.0.0.1", 0))
print(a.getsockname()[1], b.getsockname()[1])')

check "a receiver URL whose host does not resolve" 2 "cannot open" "$dec" udp://no-such-host.invalid:$p1 --cameras "$s/rig.json" -o "$work/x" --wait 5
check "a sender URL whose host does not resolve" 5 "cannot open" "$enc" "${inputs[@]}" -o udp://no-such-host.invalid:$p1
check "no sender within --wait" 2 "nothing received in 1 s" "$dec" udp://127.0.0.1:$p1 --cameras "$s/rig.json" -o "$work/x" --wait 1
if ffmpeg -hide_banner -protocols 2> /dev/null | grep -qw srt; then
  check "an SRT caller with no listener" 2 "cannot open" "$dec" "srt://127.0.0.1:$p2?connect_timeout=1000" --cameras "$s/rig.json" -o "$work/x" --wait 5
fi
check "a live Matroska output" 1 "MPEG-TS" "$enc" "${inputs[@]}" --container mkv -o udp://127.0.0.1:$p1

# The receiver first: it waits, then shows the programme and ends when the sender stops.
(timeout 60 "$dec" udp://127.0.0.1:$p1 --cameras "$work/eye.json" --real-time -o "$work/live" --wait 30 --idle 2 \
   > "$work/dec.out" 2> "$work/dec.err"; echo $? > "$work/dec.rc") &
sleep 1
check "the sender, 1 s after the receiver" 0 "sending live" "$enc" "${inputs[@]}" -o udp://127.0.0.1:$p1
wait
rc=$(cat "$work/dec.rc")
[ "$rc" -eq 0 ] && pass "the receiver ended cleanly when the sender stopped" || { fail "receiver exit $rc"; tail -3 "$work/dec.err"; }
grep -q "waiting for the programme" "$work/dec.err" && pass "the receiver said it was waiting" || fail "no waiting message"
grep -q "the programme has ended" "$work/dec.err" && pass "the receiver said the programme ended" || fail "no end message"
grep -q "20 units shown (from unit 0" "$work/dec.err" && pass "it showed every unit" || { fail "units shown"; grep "units shown" "$work/dec.err"; }

# Over SRT: the sender listens, the receiver calls; every unit arrives (SRT repairs loss itself).
if ffmpeg -hide_banner -protocols 2> /dev/null | grep -qw srt; then
  (timeout 60 "$dec" "srt://127.0.0.1:$p2?mode=caller" --cameras "$work/eye.json" --real-time -o "$work/srt" --wait 30 \
     --idle 2 > /dev/null 2> "$work/srt.err"; echo $? > "$work/srt.rc") &
  sleep 0.5
  "$enc" "${inputs[@]}" -o "srt://127.0.0.1:$p2?mode=listener" > /dev/null 2>&1
  wait
  [ "$(cat "$work/srt.rc")" -eq 0 ] && grep -q "20 units shown (from unit 0" "$work/srt.err" &&
    pass "a live programme over SRT, every unit shown" || { fail "SRT live"; tail -3 "$work/srt.err"; }
fi

# stereocast-view watches a live programme (SDL's dummy video driver: no display needed).
view=$build/decoder/stereocast-view
if [ -x "$view" ]; then
  (SDL_VIDEODRIVER=dummy timeout 60 "$view" udp://127.0.0.1:$p1 --wait 30 --idle 2 \
     > "$work/view.out" 2> "$work/view.err"; echo $? > "$work/view.rc") &
  sleep 1
  "$enc" "${inputs[@]}" -o udp://127.0.0.1:$p1 > /dev/null 2>&1
  wait
  rc=$(cat "$work/view.rc")
  [ "$rc" -eq 0 ] && grep -q "20 units shown (from unit 0" "$work/view.err" &&
    pass "stereocast-view showed the live programme and ended with it" ||
    { fail "stereocast-view live: exit $rc"; tail -3 "$work/view.err"; }
fi

check "relay: no receiver" 1 "bad arguments" "$relay" --listen udp://127.0.0.1:$p1
check "relay: --drop 200" 1 "bad arguments" "$relay" --listen udp://127.0.0.1:$p1 --to udp://127.0.0.1:$p2 --drop 200
python3 -c '
import socket, sys, time
s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM); s.bind(("127.0.0.1", int(sys.argv[1])))
open(sys.argv[2], "w").close(); time.sleep(10)' "$p2" "$work/bound" &
holder=$!
for _ in $(seq 100); do [ -e "$work/bound" ] && break; sleep 0.1; done
check "relay: a port in use" 2 "cannot listen" "$relay" --listen udp://127.0.0.1:$p2 --to udp://127.0.0.1:$p1 --wait 1
kill "$holder" 2> /dev/null
check "relay: nothing to relay within --wait" 0 "0 datagrams" "$relay" --listen udp://127.0.0.1:$p1 --to udp://127.0.0.1:$p2 --wait 1
wait
finish
