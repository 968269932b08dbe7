"""Read an MCAP file back with the reference Python reader (`pip install mcap`) as a seeking
reader does: its summary, and every message through the summary's chunk indexes; print the
message count and the last `/vehicle/state` log time (s) as JSON. Exit status 1 on a bad file.
"""

import json
import sys

from mcap.reader import make_reader


def main(path):
    with open(path, "rb") as f:
        reader = make_reader(f)
        summary = reader.get_summary()
        if summary is None:
            raise SystemExit(f"{path}: no summary section")
        count, last = 0, None
        for _schema, channel, message in reader.iter_messages():
            count += 1
            if channel.topic == "/vehicle/state":
                last = message.log_time * 1e-9
    print(json.dumps({
        "summary_messages": summary.statistics.message_count,
        "messages": count,
        "last_vehicle_state_s": last,
    }))


if __name__ == "__main__":
    main(sys.argv[1])
