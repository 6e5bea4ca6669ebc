#!/usr/bin/env bash
# Regenerate the committed sample video (videos/) and README figure (docs/figures/):
# the main job on its defaults, then a copy of its side-by-side video and one figure.
# Figures carry no date or version, so a rerun of the same code rewrites the same bytes.
#   bash docs/regenerate.sh        (with the project's virtual environment active)
set -euo pipefail
cd "$(dirname "$0")/.."
rm -rf runs/readme
python -m auv_mujoco.run --out runs/readme "$@"
cp runs/readme/videos/readme_fsmc_vs_hybrid_mujoco.mp4 videos/sample_fsmc_vs_hybrid.mp4
cp runs/readme/figures/baselines.png docs/figures/baselines.png
ls -l videos/sample_fsmc_vs_hybrid.mp4 docs/figures/baselines.png
