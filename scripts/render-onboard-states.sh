#!/usr/bin/env bash
# Renders the offboard session's state diagram (docs/onboard/states.dot -> states.png) with graphviz.
set -euo pipefail
cd "$(dirname "$0")/.."
dot -Tpng -Gdpi=110 docs/onboard/states.dot -o docs/onboard/states.png
echo "wrote docs/onboard/states.png"
