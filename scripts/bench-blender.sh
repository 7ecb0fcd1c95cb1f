#!/bin/sh
# Linework against Blender's Line Art on the same OBJ, alternating, in one run (issue 18):
#   scripts/bench-blender.sh MESH.obj [RUNS]     (default 3 runs each; medians printed)
# Linework: the whole process, mesh to SVG lines (its default line types). Blender: the whole
# process too (start-up, OBJ import, Line Art bake; scripts/blender_lineart.py), and the
# import and bake alone as it reports them.
set -eu
mesh=$1
runs=${2:-3}
here=$(cd "$(dirname "$0")/.." && pwd)
linework=${LINEWORK:-$here/build/apps/linework}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
now() { date +%s.%N; }
for i in $(seq "$runs"); do
  t0=$(now)
  "$linework" render "$mesh" --style none -q -o "$out/lines.svg"
  t1=$(now)
  blender -b --factory-startup --python "$here/scripts/blender_lineart.py" -- "$mesh" 2>/dev/null |
    grep '^LINEART' >"$out/blender.txt"
  t2=$(now)
  echo "$t0 $t1 $t2 $(cat "$out/blender.txt")"
done | awk '
  { lw[NR] = $2 - $1; bl[NR] = $3 - $2; la[NR] = $10; print "run " NR ": linework " lw[NR] " s, blender " bl[NR] " s (" substr($0, index($0, "LINEART")) ")" }
  function median(a, n,   i, j, t) { for (i = 1; i <= n; i++) for (j = i + 1; j <= n; j++) if (a[j] < a[i]) { t = a[i]; a[i] = a[j]; a[j] = t }
                                       return n % 2 ? a[(n + 1) / 2] : (a[n / 2] + a[n / 2 + 1]) / 2 }
  END { m1 = median(lw, NR); m2 = median(bl, NR); m3 = median(la, NR)
        printf "median: linework %.3f s whole process; blender %.2f s whole process, line art bake alone %.2f s; ratio %.1fx (whole), %.1fx (bake alone)\n", m1, m2, m3, m2 / m1, m3 / m1 }'
