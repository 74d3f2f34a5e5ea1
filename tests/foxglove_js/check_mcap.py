"""Reads an `oberon log export --format foxglove` MCAP with the official
`mcap` reader: every message goes, with its channel's schema, to OUT_DIR
(schemas.json, messages.jsonl) for validate.js, and a JSON summary of the
scene (counts, schema names, frames, transforms, targets) is printed.

    python3 check_mcap.py FILE.mcap OUT_DIR
"""
import json
import os
import sys

from mcap.reader import make_reader


def main(path, out_dir):
    summary = {
        "counts": {}, "schemas": {}, "frames": [], "transforms": {}, "targets": None,
        "world": None, "log_times_sorted": True, "encodings": [], "schema_encodings": [],
    }
    schemas = {}
    used = set()
    last_time = 0
    with open(path, "rb") as f, open(os.path.join(out_dir, "messages.jsonl"), "w") as out:
        reader = make_reader(f)
        for schema, channel, message in reader.iter_messages(log_time_order=False):
            topic = channel.topic
            summary["counts"][topic] = summary["counts"].get(topic, 0) + 1
            summary["schemas"][topic] = schema.name
            for key, v in (("encodings", channel.message_encoding), ("schema_encodings", schema.encoding)):
                if v not in summary[key]:
                    summary[key].append(v)
            if schema.id not in schemas:
                schemas[schema.id] = {"name": schema.name, "schema": json.loads(schema.data)}
            value = json.loads(message.data)
            out.write(json.dumps({"s": schema.id, "t": topic, "d": value}) + "\n")
            if message.log_time < last_time:
                summary["log_times_sorted"] = False
            last_time = message.log_time
            if schema.name == "foxglove.FrameTransforms":
                for t in value["transforms"]:
                    summary["transforms"][t["child_frame_id"]] = t["parent_frame_id"]
            elif schema.name == "foxglove.SceneUpdate":
                used.update(e["frame_id"] for e in value["entities"])
            elif schema.name in ("foxglove.PointCloud", "foxglove.PosesInFrame"):
                used.add(value["frame_id"])
            if topic == "/scene/world":
                summary["targets"] = [
                    {"id": e["id"], "x": e["spheres"][0]["pose"]["position"]["x"],
                     "y": e["spheres"][0]["pose"]["position"]["y"]}
                    for e in value["entities"] if e["id"].startswith("target/")
                ]
            if topic == "/SIM_WORLD":
                summary["world"] = value["landmarks"]
    with open(os.path.join(out_dir, "schemas.json"), "w") as f:
        json.dump(schemas, f)
    summary["frames"] = sorted(used)
    print(json.dumps(summary))


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
