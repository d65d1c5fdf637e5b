#!/usr/bin/env bash
# Installs the dependencies, builds koopctl, and runs the main job: the seed paper's study,
# written to results/paper (report.json and one trajectory CSV per controller).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install_deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j "$(nproc)" --target koopctl_cli
./build/koopctl simulate problems/paper_2dof.json --out results/paper
echo "wrote results/paper/report.json"
