#!/usr/bin/env bash
# Messages per second forwarded to one Foxglove client subscribed to every
# channel, and the CPU the `oberon foxglove` process used meanwhile.
#   tests/foxglove_js/measure.sh ws://127.0.0.1:8765/ SECONDS
# (run beside `oberon launch`; `npm ci` in tests/foxglove_js first).
set -euo pipefail
url=$1; secs=${2:-20}
port=${url#ws://*:}; port=${port%%/*}
pid=$(ss -ltnp "sport = :$port" | grep -o 'pid=[0-9]*' | head -1 | cut -d= -f2)
ticks=$(getconf CLK_TCK)
cpu() { awk '{print $14 + $15}' "/proc/$pid/stat"; }
before=$(cpu); t0=$(date +%s.%N)
result=$(cd "$(dirname "$0")" && node client.js rate "$url" "$secs")
after=$(cpu); t1=$(date +%s.%N)
echo "$result"
awk -v a="$after" -v b="$before" -v t0="$t0" -v t1="$t1" -v hz="$ticks" -v pid="$pid" \
  'BEGIN { printf "oberon foxglove (pid %s): %.1f%% of one core over %.1f s\n", pid, 100 * (a - b) / hz / (t1 - t0), t1 - t0 }'
