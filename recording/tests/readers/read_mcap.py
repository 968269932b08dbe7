"""Summarise an MCAP file with the reference Python reader (`pip install mcap`), as JSON.

Prints schemas, channels with encodings and message counts, the chunk compression, the last
`/vehicle/state` message decoded, and the last `/events` text. Exit status 1 on a bad file.
"""

import json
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
        last_state, last_event = None, None
        for schema, channel, message in reader.iter_messages(topics=["/vehicle/state", "/events"]):
            body = json.loads(message.data)
            if channel.topic == "/vehicle/state":
                last_state = body
            else:
                last_event = body["message"]
    print(json.dumps({
        "schemas": sorted({s.name for s in schemas.values()}),
        "channels": channels,
        "compression": compression[0] if len(compression) == 1 else compression,
        "message_count": summary.statistics.message_count,
        "last_vehicle_state": last_state,
        "last_event": last_event,
    }))


if __name__ == "__main__":
    main(sys.argv[1])
