#!/usr/bin/env bash
# Regression against stored results: the runner's series.csv and
# cells_final.csv for a short shear and a short Poiseuille run must equal,
# byte for byte, the files in tests/ref/. They were written by the code of
# 2026-12, before the stage/body redesign, and rewritten on 2026-12-24 when
# two changes moved the round-off: the pressure solve's two real rows a
# complex DFT line, and the kernel's sine and cosine from a series. The new
# files agree with the old in every number to 3e-14 relative, but two
# energies of small deviations squared: e_stretch to 1.6e-13 and e_area to
# 1.2e-10 (the area is held to 1e-6). The method is
# deterministic, so any difference is a change of the numerics, not noise.
set -u
run=${1:-build/rbc_run}
out=${2:-build/ref_check}
rm -rf "$out"; mkdir -p "$out"
fail=0
check() { # name, then the runner's keys
    local name=$1; shift
    if ! "$run" "$@" vtk=0 png=0 out="$out/$name" > "$out/$name.log" 2>&1; then
        echo "reference: FAIL $name: the run failed"; tail -5 "$out/$name.log"; fail=1; return
    fi
    # series.csv: the reference's 14 columns (rotation_deg came later, as a 15th)
    cut -d, -f1-14 "$out/$name/series.csv" > "$out/$name/series14.csv"
    for f in series cells_final; do
        got=$out/$name/$f.csv; [ $f = series ] && got=$out/$name/series14.csv
        if cmp -s "$got" "tests/ref/${name}_$f.csv"; then
            echo "reference: ok   $name $f.csv bit-identical ($(wc -c < "tests/ref/${name}_$f.csv") bytes)"
        else
            echo "reference: FAIL $name $f.csv differs from tests/ref/${name}_$f.csv"; fail=1
        fi
    done
}
check shear case=shear t_end=0.01
check poiseuille case=poiseuille t_end=0.002
exit $fail
