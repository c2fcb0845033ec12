#!/usr/bin/env bash
# Writes the outputs of every shipped scenario (run result files, the frequency-domain commands'
# JSON, static, fe-receptance, fft-receptance, a sweep) and the validation report into DIR, so
# that a refactoring can be checked to change no number: run it before and after, then
#   python3 scripts/compare-outputs.py BEFORE AFTER
# Usage: scripts/snapshot-outputs.sh DIR [BINARY]   (BINARY defaults to target/release/trackdyn)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:?usage: scripts/snapshot-outputs.sh DIR [BINARY]}
bin=${2:-target/release/trackdyn}
mkdir -p "$out"
log="$out/commands.log"
: >"$log"
run() { # name, then the command's arguments; stdout to DIR/name
  local name=$1; shift
  local status=0
  "$bin" "$@" >"$out/$name" 2>"$out/$name.stderr" || status=$?
  echo "$name: exit $status: $*" >>"$log"
}
for f in scenarios/*.toml scenarios/pads/*.toml; do
  n=$(basename "$f" .toml)
  if grep -q '^\[time\]' "$f"; then
    run "$n.run.txt" run "$f" --out "$out/$n.h5" --force --quiet
    run "$n.static.json" static "$f" --json
  else
    run "$n.bands.json" bands "$f" --json
    run "$n.receptance.json" receptance "$f" --from 10 --to 2500 --step 10 --json
    run "$n.receptance_midspan.json" receptance "$f" --from 10 --to 2500 --step 10 --at midspan --json
    run "$n.dispersion.json" dispersion "$f" --from 10 --to 2500 --step 10 --json
    run "$n.wave.json" wave "$f" --frequency 800 --json
    run "$n.pad_study.json" pad-study "$f" --json
    run "$n.decay.json" decay-rate "$f" --third-octave --json
    run "$n.moving.json" moving "$f" --speed 40 --json
    run "$n.critical.json" critical-speed "$f" --from 100 --to 600 --step 50 --json
  fi
done
run paper_table1_two_rails.receptance_both.json receptance scenarios/paper_table1_two_rails.toml \
  --from 10 --to 2500 --step 10 --rail both --json
run impulse_above_sleeper.fe_receptance.json fe-receptance scenarios/impulse_above_sleeper.toml \
  --at 0 --from 20 --to 2000 --step 20 --json
run impulse_above_sleeper.fft.json fft-receptance "$out/impulse_above_sleeper.h5" --probe 0 --json
run decay_rate_hammer.decay.json decay-rate "$out/decay_rate_hammer.h5" --third-octave --json
run pad_damping_sweep.txt sweep scenarios/sweeps/pad_damping_lognormal.toml --out "$out/pad_damping_sweep" --quiet
run validate.txt validate --report "$out/validation"
echo "snapshot written to $out (commands and exit codes in $log; each command's stderr beside its output)"
