"""Summarise a Rerun recording with the reference Python SDK (`pip install rerun-sdk`), as JSON.

Prints the recording's entity paths, its timelines, the number of blueprint stores, and the
`/plots/force/drawbar_pull_n` series as [sim_time_s, value] pairs.
"""

import json
import sys

from rerun.chunk import RrdReader


def prop(obj, name):
    """An attribute that is a property in some rerun-sdk releases and a method in others."""
    value = getattr(obj, name)
    return value() if callable(value) else value


def main(path):
    reader = RrdReader(path)
    entities, timelines, series = set(), set(), []
    for chunk in reader.stream().to_chunks():
        entities.add(prop(chunk, "entity_path"))
        timelines.update(prop(chunk, "timeline_names"))
        if prop(chunk, "entity_path") != "/plots/force/drawbar_pull_n" or prop(chunk, "is_static"):
            continue
        batch = chunk.to_record_batch()
        names = batch.schema.names
        time_col = batch.column(names.index("sim_time"))
        value_col = next(batch.column(i) for i, n in enumerate(names) if "scalars" in n.lower())
        for t, v in zip(time_col.to_pylist(), value_col.to_pylist()):
            # Durations come back as timedelta; each row holds one scalar.
            seconds = t.total_seconds() if hasattr(t, "total_seconds") else t * 1e-9
            series.append([seconds, v[0]])
    series.sort()
    print(json.dumps({
        "entities": sorted(entities),
        "timelines": sorted(timelines),
        "blueprints": len(prop(reader, "blueprints")),
        "drawbar_pull_n": series,
    }))


if __name__ == "__main__":
    main(sys.argv[1])
