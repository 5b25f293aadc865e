#!/usr/bin/env sh
# Regenerate the committed reproduction of the seed paper's Table 1 (and Figures 3 and 4) from
# knot.pts of the Power Crust distribution. Run from anywhere:  sh docs/table1/regenerate.sh
# The data folder is ../shared/data beside the repository, or $CRUSTMESH_DATA.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
data=${CRUSTMESH_DATA:-$here/../../../shared/data}
[ -d "$data" ] && data=$(cd "$data" && pwd)
knot=$data/knot.pts
[ -f "$knot" ] || { echo "knot.pts not found in $data (set CRUSTMESH_DATA)" >&2; exit 2; }

# `crustmesh poles ...` once the command line registers the subcommand; the module's own
# entry point takes exactly the same arguments.
if crustmesh poles --help >/dev/null 2>&1; then
    poles() { crustmesh poles "$@"; }
else
    poles() { python -m crustmesh.cli._poles_cmd "$@"; }
fi

# The seed's thresholds: must match Table 1 row for row.
poles "$knot" --compat powercrust --sweep 0.5,0.55,0.58,0.6,0.62,0.65 --reference seed \
    --backend cgal --csv "$here/table1.csv" --json "$here/table1.json" --plot "$here/table1"
# The threshold range the seed names (0.5 ... 1), every 0.05.
poles "$knot" --compat powercrust --sweep 0.5:1.0:0.05 --reference seed \
    --backend cgal --csv "$here/sweep.csv" --json "$here/sweep.json" --plot "$here/sweep"
