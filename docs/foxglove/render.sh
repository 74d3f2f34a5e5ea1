#!/usr/bin/env bash
# Renders docs/foxglove/scene.png from a log: exports it for Foxglove, keeps
# the last message of each /scene/ topic, and has headless Chromium draw
# docs/foxglove/scene.html with them.   docs/foxglove/render.sh LOG.mcap
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
oberon=${OBERON:-$here/../../target/debug/oberon}
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
"$oberon" log export "$1" --format foxglove -o "$work/trial.mcap"
python3 - "$work/trial.mcap" "$work/scene-data.js" <<'PY'
import json, sys
from mcap.reader import make_reader
last = {}
with open(sys.argv[1], "rb") as f:
    for schema, channel, message in make_reader(f).iter_messages():
        if channel.topic.startswith("/scene/") and schema.name != "foxglove.PointCloud":
            last[channel.topic] = json.loads(message.data)
open(sys.argv[2], "w").write("window.SCENE = " + json.dumps(last) + ";\n")
PY
cp "$here/scene.html" "$work/"
chromium --headless --no-sandbox --disable-gpu --hide-scrollbars --window-size=1200,620 \
  --screenshot="$here/scene.png" "file://$work/scene.html" 2>/dev/null
echo "wrote $here/scene.png"
