#!/usr/bin/env bash
# Runs every cargo-fuzz target for SECONDS each (default 60), seeded with the shipped assets,
# and prints the executions per target. Needs the nightly toolchain and cargo-fuzz.
set -euo pipefail
cd "$(dirname "$0")"
seconds="${1:-60}"
seed() { mkdir -p "corpus/$1"; cp "${@:2}" "corpus/$1/"; }
seed soil ../assets/soils/*.toml ../assets/soils/wong/*.toml
seed beach ../assets/terrain/*.toml
seed urdf ../assets/vehicles/*.urdf
seed sidecar ../assets/vehicles/*.tracks.toml
mkdir -p corpus/design_space
printf 'track_width_mm = [1.0, 340.0]\ntrack_length_mm = [1.0, 870.0]\ngrouser_height_mm = [0.0, 75.0]\ngrouser_spacing_mm = [50.0, 150.0]\nv_angle_deg = [0.0, 89.0]\n' \
    > corpus/design_space/table4.toml
for target in soil beach urdf sidecar design_space; do
    cargo +nightly fuzz run "$target" -- -max_total_time="$seconds" -print_final_stats=1 \
        2>&1 | tee "corpus/$target.log" | grep -E "stat::number_of_executed_units|ERROR|panicked" || true
done
