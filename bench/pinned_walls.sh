#!/bin/sh
# pinned_walls.sh OUT [TDV] [DURATION] -- where the T1s of a patch with
# pinned walls happen (docs/elastic.md, "Pinned walls").  For seeds 1 and 2
# it runs the elastic model with its defaults on a sheared lattice (40 x 26,
# noise 0.1, s = 0.2, [output] events = 1) twice, free and with
# [walls] kind = pinned, for DURATION tau (default 1), one process at a
# time, into OUT/<free|pinned>_<seed>/, and one step of the TDV model from
# the same seed for the initial mesh (OUT/init_<seed>/final.mesh).
# It prints a markdown table: every T1 of events.csv is put in the band of
# the least graph distance of its four vertices a, b, c, d from the outline
# in the initial mesh (the outline's vertices never change; distance 1: a
# vertex of a pinned cell), and the T1s of both runs are counted band by
# band up to the earlier of the two runs' last rows, with their ratio: every
# flip, and the irreversible ones (a flip of an edge back to its diagonal
# before cancels the flip that left it, as the reference's count deletes
# A-B-A pairs, reference_code.md §7).  Row "all": the whole patch.
set -eu
out=${1:?usage: pinned_walls.sh OUT [TDV] [DURATION]}
tdv=${2:-build/release/tdv}
duration=${3:-1}
mkdir -p "$out"

# scene SEED DURATION EVERY: the lattice scene (the TDV model; the elastic
# sections are added below).
scene() {
  printf '[run]\nseed = %s\nduration = %s\noutput_every = %s\n' "$1" "$2" "$3"
  printf '[initial]\nnx = 40\nny = 26\nshear = 0.2\n[output]\npictures = 0\nevents = 1\n'
}

for seed in 1 2; do
  scene "$seed" 0.005 1 >"$out/init_$seed.ini"
  "$tdv" run "$out/init_$seed.ini" --out "$out/init_$seed" 2>/dev/null
  for walls in free pinned; do
    { scene "$seed" "$duration" 20; printf '[cells]\nmodel = elastic\n'
      if [ "$walls" = pinned ]; then printf '[walls]\nkind = pinned\n'; fi; } >"$out/${walls}_$seed.ini"
    "$tdv" run "$out/${walls}_$seed.ini" --out "$out/${walls}_$seed" 2>/dev/null || [ $? -eq 1 ]
  done
done

echo "| seed | band | vertices | T1s free | T1s pinned | pinned / free | irreversible free | irreversible pinned | pinned / free | up to t |"
echo "|---|---|---|---|---|---|---|---|---|---|"
for seed in 1 2; do
  end() { tail -n 1 "$out/$1_$seed/series.csv" | cut -d, -f2; }
  awk -v seed="$seed" -v tf="$(end free)" -v tp="$(end pinned)" '
    FNR == 1 { file++ }
    file == 1 && $1 == "vertices" { nv = $2; vline = FNR; next }
    file == 1 && vline && FNR <= vline + nv { if ($6 == 0) { dist[$1] = 0; queue[nq++] = $1 } next }
    file == 1 && $1 == "faces" { nf = $2; fline = FNR; next }
    file == 1 && fline && FNR <= fline + nf {
      for (i = 2; i <= 4; i++) for (j = 2; j <= 4; j++) if (i != j) nb[$i, ++deg[$i]] = $j
      next
    }
    file == 2 && FNR == 1 {          # breadth-first distances from the outline
      for (h = 0; h < nq; h++) {
        v = queue[h]
        for (k = 1; k <= deg[v]; k++) { w = nb[v, k]; if (!(w in dist)) { dist[w] = dist[v] + 1; queue[nq++] = w } }
      }
      for (v in dist) { d = dist[v] > 6 ? 6 : dist[v]; cells[d]++ }
      tend = tf < tp ? tf : tp
    }
    file >= 2 && FNR == 1 { FS = ","; $0 = $0; for (i = 1; i <= NF; i++) c[$i] = i; next }
    file >= 2 && $(c["t"]) <= tend + 1e-9 {
      d = 6
      for (i = 4; i <= 7; i++) if (dist[$i] < d) d = dist[$i]
      ab = ($4 < $5) ? $4 "-" $5 : $5 "-" $4
      cd = ($6 < $7) ? $6 "-" $7 : $7 "-" $6
      n[file, d]++
      # Per edge a stack of its diagonals; a flip back to the one before
      # cancels the flip that left it (the reference deletes A-B-A pairs).
      e = file SUBSEP $3
      if (!((e, 0) in diag)) { diag[e, 0] = ab; depth[e] = 0; edges[e] = 1 }
      if (depth[e] > 0 && diag[e, depth[e] - 1] == cd) depth[e]--
      else { depth[e]++; diag[e, depth[e]] = cd; band[e, depth[e]] = d }
    }
    END {
      for (e in edges) { split(e, fe, SUBSEP); for (k = 1; k <= depth[e]; k++) kept[fe[1], band[e, k]]++ }
      for (d = 0; d <= 7; d++) {     # 7: the whole patch
        f = 0; p = 0; fk = 0; pk = 0
        for (b = (d == 7 ? 0 : d); b <= (d == 7 ? 6 : d); b++) {
          f += n[2, b]; p += n[3, b]; fk += kept[2, b]; pk += kept[3, b]; v += (d == 7 ? 0 : cells[b])
        }
        printf "| %s | %s | %d | %d | %d | %s | %d | %d | %s | %.3f |\n", seed,
               (d == 7 ? "all" : d == 6 ? ">= 6" : d), (d == 7 ? nq : cells[d]), f, p,
               (f ? sprintf("%.2f", p / f) : "-"), fk, pk, (fk ? sprintf("%.2f", pk / fk) : "-"), tend
      }
    }' "$out/init_$seed/final.mesh" "$out/free_$seed/events.csv" "$out/pinned_$seed/events.csv"
done
