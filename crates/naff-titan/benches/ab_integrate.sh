#!/usr/bin/env bash
# A/B timing of `naff titan integrate` between builds, interleaved so that the machine's
# drift (±3 % over minutes here) hits every build alike; prints the median CPU time.
#
# usage: benches/ab_integrate.sh ROUNDS YEARS EPHEMERIS LABEL=BINARY [LABEL=BINARY ...]
#   e.g. benches/ab_integrate.sh 7 2500 tass:../shared/data/tass17 \
#          before=/tmp/naff_before after=target/release/naff
set -euo pipefail
rounds=$1 years=$2 ephemeris=$3
shift 3
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for round in $(seq "$rounds"); do
  for spec in "$@"; do
    label=${spec%%=*} binary=${spec#*=}
    /usr/bin/time -o "$out/time" -f "%U" "$binary" titan integrate --ephemeris "$ephemeris" \
      --quiet --years "$years" --out "$out/$label" >/dev/null
    cat "$out/time" >>"$out/$label.times"
  done
done
for spec in "$@"; do
  label=${spec%%=*}
  sort -n "$out/$label.times" | awk -v l="$label" '{t[NR]=$1} END {printf "%s: median %s s, min %s s, %d runs\n", l, t[int((NR+1)/2)], t[1], NR}'
done
