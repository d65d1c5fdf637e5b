#!/usr/bin/env bash
# Installs the dependencies, builds koopctl, and runs the main job: the seed paper's study
# (`koopctl reproduce`), written to results/paper: report.json and trajectories of every
# controller, the identified KFOSMC model, reproduction.json, and claims.md (the paper's claims
# beside what koopctl measures).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install_deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j "$(nproc)" --target koopctl_cli
./build/koopctl reproduce --out results/paper
