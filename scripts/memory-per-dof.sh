#!/usr/bin/env bash
# Peak resident memory of a linear run against track length: the impulse scenario
# (scenarios/impulse_above_sleeper.toml: Table 1 Timoshenko track, 10 elements per span) on
# 2,001, 6,001 and 20,001 sleepers, 200 steps, two snapshots, written to HDF5 like any run.
# Measured with GNU time's "Maximum resident set size"; prints per length the DOFs, the peak
# and, from the longest and shortest runs, the bytes per DOF beyond the fixed base.
#
#   scripts/memory-per-dof.sh            # builds the release binary first
#   SLEEPERS="2001 20001" scripts/memory-per-dof.sh
set -euo pipefail
cd "$(dirname "$0")/.."
export CARGO_PROFILE_RELEASE_INCREMENTAL=true
cargo build --release --quiet
bin=target/release/trackdyn
[ -x /usr/bin/time ] || { echo "needs GNU time (/usr/bin/time; Debian package 'time')" >&2; exit 2; }
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
sleepers=${SLEEPERS:-"2001 6001 20001"}
printf '%9s %9s %12s\n' sleepers DOFs "peak RSS kB"
rows=()
for n in $sleepers; do
  sed -e "s/^sleepers = 201 /sleepers = $n /" \
      -e 's/^duration = 0.5 /duration = 0.004 /' \
      -e 's/^snapshots = .*/snapshots = [2.0e-4, 1.0e-3]/' \
      -e "s/^file = .*/file = \"run_$n.h5\"/" \
      scenarios/impulse_above_sleeper.toml > "$dir/run_$n.toml"
  grep -q "^sleepers = $n " "$dir/run_$n.toml" || { echo "scenario edit failed" >&2; exit 1; }
  # DOFs (src/fe/mesh.rs): two per rail node, (n - 1) * 10 + 1 nodes, plus one per sleeper.
  dofs=$(( 2 * ((n - 1) * 10 + 1) + n ))
  kb=$(/usr/bin/time -v "$bin" run -q --force --out "$dir/run_$n.h5" "$dir/run_$n.toml" 2>&1 >/dev/null \
        | awk -F: '/Maximum resident set size/ {gsub(/ /, "", $2); print $2}')
  printf '%9d %9d %12d\n' "$n" "$dofs" "$kb"
  rows+=("$dofs $kb")
done
first=(${rows[0]}); last=(${rows[-1]})
awk -v d0="${first[0]}" -v k0="${first[1]}" -v d1="${last[0]}" -v k1="${last[1]}" 'BEGIN {
  slope = (k1 - k0) * 1024 / (d1 - d0);
  printf "bytes per DOF beyond the base: %.0f; base: %.1f MB\n", slope, (k0 * 1024 - slope * d0) / 1e6 }'
echo "load average: $(cut -d' ' -f1-3 /proc/loadavg)"
