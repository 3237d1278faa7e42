#!/usr/bin/env bash
# tools/dt_study.sh [OUT]: time-step convergence of the two schemes
# (make validate). E5, s* = 0.55: the centroid rise over the first 20 ms at
# dt = 1, 0.5 and 0.25 us, for scheme=lie and scheme=order2; for each, the
# observed order p = log2((r1 - r05)/(r05 - r025)), the Richardson limit
# r025 + (r025 - r05)/(2^p - 1) and the error at 1 us against it. When the
# two differences are below 1e-4 of the rise (the scheme has converged to
# the digits the runs resolve) the order is not defined by them and the
# limit is taken as the dt = 0.25 us value: said so in the table.
# Writes OUT/dt_study.md (default out/validate) and prints it; runs two at
# a time (~15 min on 2 cores).
set -u
top=$(cd "$(dirname "$0")/.." && pwd)
run=$top/build/rbc_run
out=${1:-$top/out/validate}
mkdir -p "$out"
[ -x "$run" ] || { echo "dt_study: build/rbc_run missing (make build/rbc_run)"; exit 1; }
jobs=()
for sch in lie order2; do
  for dt in 1e-6 5e-7 2.5e-7; do
    d=$out/e5_${sch}_$dt
    if [ -s "$d/series.csv" ] && [ -s "$d/done" ]; then continue; fi
    ev=$(awk -v d=$dt 'BEGIN { printf "%d", 1e-3 / d + 0.5 }')
    jobs+=("$sch $dt $ev $d")
  done
done
running=0
for j in "${jobs[@]}"; do
  set -- $j
  echo "dt_study: E5 s* = 0.55, scheme=$1, dt = $2 s"
  ( "$run" case=migrate s_star=0.55 dt=$2 t_end=0.02 every=$3 vtk=0 png=0 scheme=$1 out=$4 > "$4.log" 2>&1 \
      && echo ok > "$4/done" ) &
  running=$((running + 1))
  if [ $running -ge 2 ]; then wait -n; running=$((running - 1)); fi
done
wait
rise20() { awk -F, 'NR == 2 { y0 = $4 } NR > 1 && $1 <= 0.02 + 1e-9 { y = $4 } END { printf "%.7f", 1e6 * (y - y0) }' "$1"; }
{
  echo "| scheme | dt = 1 us | 0.5 us | 0.25 us | observed order | Richardson limit | error at 1 us |"
  echo "| --- | --- | --- | --- | --- | --- | --- |"
  for sch in lie order2; do
    a=$(rise20 "$out/e5_${sch}_1e-6/series.csv"); b=$(rise20 "$out/e5_${sch}_5e-7/series.csv")
    c=$(rise20 "$out/e5_${sch}_2.5e-7/series.csv")
    awk -v s=$sch -v a=$a -v b=$b -v c=$c 'BEGIN {
      d1 = a - b; d2 = b - c; tiny = 1e-4 * (c < 0 ? -c : c)
      if ((d1 < 0 ? -d1 : d1) < tiny && (d2 < 0 ? -d2 : d2) < tiny) {
        printf "| %s | %.4f | %.4f | %.4f | not resolved (|differences| %.1e, %.1e um < 1e-4 of the rise) | %.4f (the 0.25 us value) | %.3f %% |\n", s, a, b, c, d1, d2, c, 100 * (a - c) / c
      } else {
        p = log(d1 / d2) / log(2); lim = c + (c - b) / (2 ^ p - 1)
        printf "| %s | %.4f | %.4f | %.4f | %.2f | %.4f | %.2f %% |\n", s, a, b, c, p, lim, 100 * (lim - a) / lim
      }
    }'
  done
} > "$out/dt_study.md"
echo "E5, s* = 0.55: centroid rise over the first 20 ms (um)"
cat "$out/dt_study.md"
