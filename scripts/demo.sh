#!/bin/sh
# The headless demo: builds the 6 s scene, bakes it with the shipped model,
# saves build/demo.blend and renders docs/preview.png.
#   scripts/demo.sh [--blend PATH] [--preview PATH] [--model PATH] [--fps N]
set -e
here=$(cd "$(dirname "$0")" && pwd)
exec blender -b --factory-startup --python-exit-code 1 --python "$here/demo.py" -- "$@"
