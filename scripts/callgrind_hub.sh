#!/bin/bash
# Instructions the hub spends per 100 B round trip (two messages) of a
# ping-pong: the hub runs under callgrind, echo and ping natively; a run of
# 1000 round trips is subtracted from one of 4000, so start-up cancels.
#   scripts/callgrind_hub.sh [OBERON]   (default target/release/oberon)
# Needs valgrind. Keeps the profiles in a temporary folder and prints it.
set -euo pipefail
BIN=${1:-target/release/oberon}
DIR=$(mktemp -d)

hub_instructions() {
    local iterations=$1 out=$DIR/hub-$1.callgrind port
    port=$(python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1])')
    valgrind --tool=callgrind --callgrind-out-file="$out" "$BIN" hub \
        --listen "127.0.0.1:$port" --ping-timeout 60 >/dev/null 2>"$out.log" &
    local hub=$!
    # valgrind starts slowly: wait until the hub accepts.
    for _ in $(seq 100); do
        if (exec 3<>"/dev/tcp/127.0.0.1/$port") 2>/dev/null; then break; fi
        sleep 0.2
    done
    "$BIN" bench-role echo --hub "127.0.0.1:$port" >/dev/null 2>"$out.echo" &
    sleep 1
    "$BIN" bench-role ping --hub "127.0.0.1:$port" --sizes 100 --iterations "$iterations" \
        >"$out.ping" 2>&1
    kill -INT "$hub"
    wait "$hub" || true
    sed -n 's/^summary: //p' "$out"
}

short=$(hub_instructions 1000)
long=$(hub_instructions 4000)
# Each run also warms up with a tenth more round trips.
echo "hub instructions per round trip: $(( (long - short) / 3300 ))  (profiles in $DIR)"
