#!/bin/sh
# No controller listens: the confirmed pick waits [run] link_wait_s for
# one, is dropped, and the run ends with exit code 21 (docs/perception.md),
# not 20, so a script can tell "robot said no" from "no robot".
set -eu
python3 tools/cell.py --scene sim_controller/scenes/demo.scene \
    --out "${BUILD:-build}/e2e/no_controller" --no-controller
