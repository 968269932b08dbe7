"""Summarise an MCAP file with the reference Python reader (`pip install mcap`), as JSON.

Prints schemas, channels with encodings and message counts, the chunk compression, the last
`/vehicle/state` and `/shoe/state` messages decoded, the last `/events` text, and the last
`/dem/particles` point cloud unpacked (its fields, point count, and the z range of its points).
Exit status 1 on a bad file.
"""

import base64
import json
import struct
import sys

from mcap.reader import make_reader


def main(path):
    with open(path, "rb") as f:
        reader = make_reader(f)
        summary = reader.get_summary()
        if summary is None:
            raise SystemExit(f"{path}: no summary section (file not closed?)")
        schemas = {sid: s for sid, s in summary.schemas.items()}
        counts = summary.statistics.channel_message_counts
        channels = {}
        for cid, ch in summary.channels.items():
            channels[ch.topic] = {
                "schema": schemas[ch.schema_id].name,
                "schema_encoding": schemas[ch.schema_id].encoding,
                "message_encoding": ch.message_encoding,
                "count": counts.get(cid, 0),
            }
        compression = sorted({c.compression for c in summary.chunk_indexes})
        last = {}
        topics = ["/vehicle/state", "/shoe/state", "/events", "/dem/particles"]
        for schema, channel, message in reader.iter_messages(topics=topics):
            last[channel.topic] = json.loads(message.data)
        cloud = last.get("/dem/particles")
        if cloud is not None:
            data = base64.b64decode(cloud["data"])
            stride = cloud["point_stride"]
            z = cloud["fields"][[f["name"] for f in cloud["fields"]].index("z")]["offset"]
            zs = [struct.unpack_from("<f", data, i + z)[0] for i in range(0, len(data), stride)]
            cloud = {
                "fields": [[f["name"], f["offset"], f["type"]] for f in cloud["fields"]],
                "point_stride": stride,
                "points": len(data) // stride,
                "z_range": [min(zs), max(zs)] if zs else None,
            }
    print(json.dumps({
        "schemas": sorted({s.name for s in schemas.values()}),
        "channels": channels,
        "compression": compression[0] if len(compression) == 1 else compression,
        "message_count": summary.statistics.message_count,
        "last_vehicle_state": last.get("/vehicle/state"),
        "last_shoe_state": last.get("/shoe/state"),
        "last_event": last.get("/events", {}).get("message"),
        "last_point_cloud": cloud,
    }))


if __name__ == "__main__":
    main(sys.argv[1])
