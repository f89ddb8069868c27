#!/usr/bin/env bash
# Regenerate the example experiment dataset in examples/experiments/ from our own simulation.
# Every file is labelled source: simulation in its sidecar. Takes about a minute.
set -euo pipefail
cd "$(dirname "$0")"
work=$(mktemp -d)
cat > "$work/engine.yaml" <<'YAML'
droplets: {n: 40}
hopper: {exit_width: 1.4, channel_width: 5.0}
integrator: {method: rk4, dt: 0.1, viscous: lagged}
packing: {max_time: 1000.0}
run: {exits: 200, transient_exits: 20, transient_window: 10, transient_tol: 0.3, sample_dt: 10.0}
YAML
for spec in "smooth 3.0e-2 1.0e-3" "intermediate 1.0e-2 1.0e-4" "avalanche 1.0e-3 1.0e-4"; do
  set -- $spec
  hopperflow simulate "$work/engine.yaml" -o "$work/$1.nc" --quiet --set driving.rate=$2 --set driving.stiffness=$3
  hopperflow export "$work/$1.nc" -o "experiments/sim_$1.csv" --id "sim_$1"
done
# trajectories in trackpy's layout: 300 frames, one every 2 time units, from the end of the transient
hopperflow simulate "$work/engine.yaml" -o "$work/tracks.nc" --quiet --set driving.rate=8.0e-2 \
  --set driving.stiffness=1.0e-3 --set run.exits=1000 --set run.max_time=4000 \
  --set run.transient_snapshots=300 --set run.transient_snapshot_dt=2.0
hopperflow export "$work/tracks.nc" -o experiments/sim_tracks.csv --tracks --id sim_tracks
rm -rf "$work"
