#!/usr/bin/env bash
# A live programme to 8 receivers behind a lossy relay, on the loopback only (spec/containers.md
# §5): stereocast-enc sends a synthetic 320x180 sequence as MPEG-TS over UDP to stereocast-relay,
# which forwards it to 8 stereocast-dec receivers, dropping 1% of the datagrams at random and
# bursts of 15 (one every 1000 datagrams on average), independently per receiver. Receiver 0 starts before the sender (it waits); the
# others join at different times. Each must hold the programme to its end, start at a random-access
# unit, lose only the units whose PES packets the relay damaged and the rest of their periods,
# and say what it lost. Prints the figures: receivers held, units lost against units damaged,
# join times, latency. Run by ctest as live.relay_8_receivers; with --eval, a longer programme
# (tests/live/README.md).
# Usage: relay_receivers.sh BUILD_DIR [--eval]
set -u
build=$1
eval_mode=${2:-}
source "$(dirname "$0")/../cli/lib.sh"
synth=$build/samples/stereocast-synth
enc=$build/encoder/stereocast-enc
dec=$build/decoder/stereocast-dec
relay=$build/bitstream/tools/stereocast-relay
frames=100; fps=10; gop=0.5; receivers=8
[ "$eval_mode" = "--eval" ] && frames=400

"$synth" sequence --scene boxes --frames "$frames" --size 320x180 --fps "$fps" -o "$work/s" > /dev/null 2>&1 ||
  { echo "synth failed"; exit 1; }
s=$work/s
# A small camera keeps 8 receivers' synthesis cheap on a shared 2-core machine: what is
# measured is the transport, not the warp.
python3 - "$s/rig.json" "$work/eye.json" <<'PY'
import json, sys
c = json.load(open(sys.argv[1]))["cameras"][0]
k = 0.25
K = [[c["K"][0][0] * k, 0, (c["K"][0][2] + 0.5) * k - 0.5], [0, c["K"][1][1] * k, (c["K"][1][2] + 0.5) * k - 0.5], [0, 0, 1]]
json.dump({"cameras": [{"name": "eye", "width": 80, "height": 45, "C": c["C"], "K": K, "R": c["R"]}]}, open(sys.argv[2], "w"))
PY
# Free UDP ports on the loopback (bound, read, released: the kernel does not hand them out
# again at once).
ports=($(python3 - "$((receivers + 1))" <<'PY'
import socket, sys
socks = [socket.socket(socket.AF_INET, socket.SOCK_DGRAM) for _ in range(int(sys.argv[1]))]
for s in socks: s.bind(("127.0.0.1", 0))
print(" ".join(str(s.getsockname()[1]) for s in socks))
PY
))
to=()
for r in $(seq 1 "$receivers"); do to+=(--to "udp://127.0.0.1:${ports[$r]}"); done
"$relay" --listen "udp://127.0.0.1:${ports[0]}" "${to[@]}" --drop 1 --burst 15 --burst-every 1000 \
  --seed 7 --idle 4 --wait 90 --log "$work/relay.json" 2> "$work/relay.err" &
relay_pid=$!
start_receiver() {
  local r=$1
  timeout 150 "$dec" "udp://127.0.0.1:${ports[$((r + 1))]}" --cameras "$work/eye.json" --real-time \
    -o "$work/r$r" --wait 90 --idle 3 --live-report "$work/r$r.json" > "$work/r$r.out" 2> "$work/r$r.err"
  echo $? > "$work/r$r.rc"
}
start_receiver 0 &   # before the sender: it waits
sleep 1
"$enc" --left "$s/left_%04d.png" --right "$s/right_%04d.png" --delta-left "$s/left_delta_%04d.exr" \
  --delta-right "$s/right_delta_%04d.exr" --rig "$s/rig.json" --fps "$fps" --bitrate 600k \
  --gop "$gop" --video-preset ultrafast -o "udp://127.0.0.1:${ports[0]}" --send-log "$work/send.csv" \
  > "$work/enc.out" 2> "$work/enc.err" &
enc_pid=$!
for r in $(seq 1 $((receivers - 1))); do
  sleep 0.7
  start_receiver "$r" &
done
wait "$enc_pid" && pass "the sender sent the programme" || { fail "the sender failed"; tail -3 "$work/enc.err"; }
wait "$relay_pid" && pass "the relay ended when the sender stopped" || fail "the relay failed"
wait
for r in $(seq 0 $((receivers - 1))); do
  rc=$(cat "$work/r$r.rc")
  # 0, or 3 when the receiver reports the damage it met (spec: damaged units skipped).
  if [ "$rc" -eq 0 ] || [ "$rc" -eq 3 ]; then pass "receiver $r ended cleanly (exit $rc)"
  else fail "receiver $r: exit $rc"; tail -3 "$work/r$r.err"; fi
done
grep -h "units shown" "$work"/r*.err | sed 's/^/    /'
python3 - "$work" "$receivers" "$gop" "$fps" <<'PY'
import csv, json, statistics, sys
work, n, gop, fps = sys.argv[1], int(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4])
period = max(1, round(gop * fps))
sent = {int(r["index"]): (int(r["pts"]), r["random_access"] == "1") for r in csv.DictReader(open(f"{work}/send.csv"))}
by_pts = {pts: i for i, (pts, _) in sent.items()}
last = max(sent)
relay = json.load(open(f"{work}/relay.json"))
ok = True
held = 0; lost_all = 0; damaged_all = 0; joins = []; latencies = []
for r in range(n):
    rep = json.load(open(f"{work}/r{r}.json"))
    damaged = set()
    for pts_list in relay["receivers"][r]["damaged_pts"].values():
        damaged |= {by_pts[p] for p in pts_list if p in by_pts}
    shown = rep["shown"]
    if not shown:
        print(f"FAIL: receiver {r} showed nothing"); ok = False; continue
    first, end = shown[0], shown[-1]
    problems = []
    if not sent[first][1]: problems.append(f"first unit {first} is not random-access")
    # After its last picture, the receiver may only have lost damaged periods too.
    lost = set(rep["lost"]) | set(range(end + 1, last + 1))
    # Each lost unit: damaged itself, or after a damaged unit of its period.
    unexplained = [u for u in lost if not any(d // period == u // period and d <= u for d in damaged)]
    if unexplained: problems.append(f"lost undamaged units {sorted(unexplained)[:8]}")
    shown_damaged = sorted(set(shown) & damaged)
    if shown_damaged: problems.append(f"showed damaged units {shown_damaged[:8]}")
    in_range = {d for d in damaged if first <= d <= end}
    if problems:
        print(f"FAIL: receiver {r}: " + "; ".join(problems)); ok = False
    else:
        print(f"ok: receiver {r}: from unit {first} to {end} of {last}, {len(lost)} lost, {len(in_range)} damaged by the relay, each loss within a damaged unit's period")
        held += 1
    lost_all += len(lost); damaged_all += len(in_range)
    if r > 0: joins.append(rep["joined_after_s"])
    latencies += rep["latency_ms"]
print(f"figures: {held}/{n} receivers held; {lost_all} units lost against {damaged_all} damaged "
      f"(period {period} units); join after start: median {statistics.median(joins):.2f} s, worst {max(joins):.2f} s; "
      f"latency from the sender's output: median {statistics.median(latencies):.1f} ms, worst {max(latencies):.1f} ms; "
      f"relay: {relay['datagrams']} datagrams, {sum(x['dropped'] for x in relay['receivers'])} dropped")
sys.exit(0 if ok and held == n else 1)
PY
[ $? -eq 0 ] && pass "every receiver lost only damaged units and their periods" || fail "receivers' losses"
finish
