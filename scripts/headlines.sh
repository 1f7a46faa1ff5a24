#!/usr/bin/env bash
# The paper's three headlines, each as a table anyone can rerun (docs/validation.md,
# "The paper's headlines"; docs/modelling.md, "Paper headlines"):
#   1. hierarchy: the branch tables nearest the paper's N = 5 ratios;
#   2. sensitivity: rho(K_x) with x0 held and with the preload K_x x0 held;
#   3. cycle 2 under the measured-resistance reading: what each candidate
#      reading does to the five cycle-2 figures, one reading at a time.
# Uses an already built CLI: SMA_ACTUATOR=path (default target/release/sma-actuator).
# Every table runs under one form of the constitutive law: LAW=integrated (the
# default, constitutive_law = 1) or LAW=paper_rate (eq (2) as printed,
# constitutive_law = 2, the law of version 0.1's figures).
# Outputs go to out/headlines/$LAW/.
set -euo pipefail
cd "$(dirname "$0")/.."

bin="${SMA_ACTUATOR:-${CARGO_TARGET_DIR:-target}/release/sma-actuator}"
law="${LAW:-integrated}"
case "$law" in
    integrated) code=1 ;;
    paper_rate) code=2 ;;
    *) echo "headlines.sh: LAW must be integrated or paper_rate, got '$law'" >&2; exit 1 ;;
esac
out="out/headlines/$law"
mkdir -p "$out"
[ -x "$bin" ] || { echo "headlines.sh: no CLI at $bin (cargo build --release, or set SMA_ACTUATOR)" >&2; exit 1; }

echo "constitutive law: $law (constitutive_law = $code)"
echo

echo "== 1. hierarchy: branch tables nearest the paper's N = 5 ratios ($law) =="
for preset in paper-measured-resistance table1; do
    "$bin" hierarchy --constitutive-law "$law" --fit-paper --fit-preset "$preset" \
        --fit-csv "$out/hierarchy_fit_$preset.csv"
done
"$bin" hierarchy --constitutive-law "$law" --fit-paper --fit-angles-deg 30,35,40,45,50 \
    --fit-show 3 --fit-csv "$out/hierarchy_fit_angles.csv"

echo "== 2. sensitivity: x0 held (default) and the preload K_x x0 held ($law) =="
for mode in x0 preload; do
    flag=()
    [ "$mode" = preload ] && flag=(--hold-preload)
    "$bin" sweep --constitutive-law "$law" "${flag[@]}" --out-dir "$out/sweep-$mode" \
        | grep -E '^(constitutive law:|outcomes:|factor |V_in |l0 |alpha |K_x |n |h_T )'
done

echo "one factor at Table 1 ($law): cycle-2 peak force [N] at K_x = 400 / 584 / 800 N/m"
for mode in x0 preload; do
    line="  $mode held:"
    for k in 400 584 800; do
        p=(--param constitutive_law=$code --param spring_stiffness=$k)
        [ "$mode" = preload ] && p+=(--param "spring_predisplacement=$(awk -v k=$k 'BEGIN { printf "%.12g", 584 * 0.085 / k }')")
        f="$("$bin" simulate "${p[@]}" --csv "$out/kx.csv" --plot "$out/kx.png" | grep -F '| peak force [N] | 2 |' | cut -d'|' -f4 | tr -d ' ')"
        line="$line $f"
    done
    echo "$line"
done

echo
echo "== 3. cycle 2 under paper-measured-resistance, one reading at a time ($law) =="
# One row: the reading's name, then simulate's options.
row() {
    local name="$1"
    shift
    local txt csv
    txt="$("$bin" simulate --preset paper-measured-resistance --param constitutive_law=$code "$@" \
        --csv "$out/cycle2.csv" --plot "$out/cycle2.png")"
    cell() { grep -F "| $1 | 2 |" <<<"$txt" | cut -d'|' -f4 | tr -d ' '; }
    # The force at the end of the second pulse (t = 35 s), where Fig. 4b/5 peak.
    f35="$(awk -F, '$1 == 35 { printf "%.1f", $7 }' "$out/cycle2.csv")"
    printf '| %s | %s | %s | %s | %s | %s | %s |\n' "$name" \
        "$(cell 'peak force [N]')" "$(cell 'peak temperature [°C]')" \
        "$(cell 'peak stress [MPa]')" "$(cell 'peak stroke [µm]')" \
        "$(cell 'min martensite fraction')" "$f35"
}
echo "| reading | F2 [N] | T2 [°C] | σ2 [MPa] | Δx2 [µm] | ξ_min,2 | F at 35 s [N] |"
echo "|---|---:|---:|---:|---:|---:|---:|"
echo "| paper (simulation) | 150 | 94 | 106 | 270 | 0.91 | — |"
row "as landed (h_T = 70)"
for h in 40 55 69.3 69.5 70.5 85 100; do
    row "h_T = $h W/m²K" --param convection_coefficient=$h
done
row "latent heat in (ΔH = 24 kJ/kg)" --param latent_heat=24000
row "pre-stress K_x x0/(n A) = 20.2 MPa, no cos α (x0 cos α = 65.11 mm)" --param spring_predisplacement=0.0651137777
row "pre-stress K_x x0/(n A cos² α) = 34.5 MPa (x0 / cos α = 110.96 mm)" --param spring_predisplacement=0.1109596196
row "l0 = 1 m / 12 = 83.33 mm" --param wire_length=0.0833333333333
row "0.01 s grid → 0.001 s grid" --output-step 0.001
