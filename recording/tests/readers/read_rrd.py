"""Summarise a Rerun recording with the reference Python SDK (`pip install rerun-sdk`), as JSON.

Prints the recording's entity paths, its timelines, the number of blueprint stores, and the
temporal rows of a few components as [sim_time_s, batch] pairs, sorted by time (a batch is the
row's list of values):
- `drawbar_pull_n`: `/plots/force/drawbar_pull_n` scalars;
- `hull_translation`: `/world/vehicle/hull` translations;
- `arrows_fl`: `/world/contact/fl` arrow vectors;
and, for each DEM patch entity `/world/dem/patch_<k>`, `particle_frames`: [sim_time_s, entity,
points, [x min, x max], [z min, z max]] per logged frame.
"""

import json
import sys

from rerun.chunk import RrdReader

# Output key: (entity path, substring of the component column's name).
ROWS = {
    "drawbar_pull_n": ("/plots/force/drawbar_pull_n", "scalars"),
    "hull_translation": ("/world/vehicle/hull", "translation"),
    "arrows_fl": ("/world/contact/fl", "vectors"),
}


def prop(obj, name):
    """An attribute that is a property in some rerun-sdk releases and a method in others."""
    value = getattr(obj, name)
    return value() if callable(value) else value


def seconds(t):
    """Durations come back as timedelta or as integer nanoseconds."""
    return t.total_seconds() if hasattr(t, "total_seconds") else t * 1e-9


def main(path):
    reader = RrdReader(path)
    entities, timelines = set(), set()
    rows = {key: [] for key in ROWS}
    frames = []
    for chunk in reader.stream().to_chunks():
        entity = prop(chunk, "entity_path")
        entities.add(entity)
        timelines.update(prop(chunk, "timeline_names"))
        if prop(chunk, "is_static"):
            continue
        if entity.startswith("/world/dem/patch_"):
            batch = chunk.to_record_batch()
            names = batch.schema.names
            column = next((i for i, n in enumerate(names) if "positions" in n.lower()), None)
            if column is not None:
                times = batch.column(names.index("sim_time")).to_pylist()
                for t, points in zip(times, batch.column(column).to_pylist()):
                    if not points:
                        continue
                    xs = [p[0] for p in points]
                    zs = [p[2] for p in points]
                    frames.append([seconds(t), entity, len(points), [min(xs), max(xs)],
                                   [min(zs), max(zs)]])
        for key, (wanted, component) in ROWS.items():
            if entity != wanted:
                continue
            batch = chunk.to_record_batch()
            names = batch.schema.names
            column = next(
                (i for i, n in enumerate(names) if component in n.lower()), None
            )
            if column is None:
                continue
            times = batch.column(names.index("sim_time")).to_pylist()
            values = batch.column(column).to_pylist()
            rows[key].extend([seconds(t), v] for t, v in zip(times, values) if v is not None)
    print(json.dumps({
        "entities": sorted(entities),
        "timelines": sorted(timelines),
        "blueprints": len(prop(reader, "blueprints")),
        **{key: sorted(r, key=lambda p: p[0]) for key, r in rows.items()},
        "particle_frames": sorted(frames, key=lambda f: f[0]),
    }))


if __name__ == "__main__":
    main(sys.argv[1])
