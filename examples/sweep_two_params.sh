#!/bin/sh
# A two-parameter sweep of the default scenario: bearing noise (numeric, the x axis of one plot)
# against the fusion mode (categorical, one curve per value), 4 seeds each: 32 runs of 20
# simulated seconds, about 20 s on two cores. Its plot
# plots/position_rmse_m_vs_sensor.angle_noise_std_deg.png is docs/images/sweep_two_params.png.
#
#   examples/sweep_two_params.sh [TOTALSIM] [OUT_DIR]
set -eu
totalsim=${1:-build/release/apps/totalsim/totalsim}
out=${2:-runs/sweep_two_params}
"$totalsim" sweep scenarios/square_loop.yaml --set duration_s=20 \
  --param sensor.angle_noise_std_deg=0.01,0.1,0.25,0.5,1 \
  --param localization.fusion=ekf,total_only \
  --seeds 4 --out "$out"
