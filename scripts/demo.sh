#!/usr/bin/env bash
# Sets everything up and runs the main job on the embedded default data
# (configs/demo.yaml over datasets/pcl_people, a real Kinect frame), then shows
# what the cache holds and where the outputs are.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
build/orpose run configs/demo.yaml "$@"
build/orpose status configs/demo.yaml --shards
echo
echo "outputs (EXR, inspect with: oiiotool --info -v FILE):"
find workspace/cache -name '*.exr' | sort | head -20
echo
echo "skeleton candidates (JSON) and overlays (JPEG):"
find workspace/cache/pose3dps -name 'frame_*.json' -o -name 'frame_*.jpg' | sort | head -10
