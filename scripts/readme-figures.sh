#!/usr/bin/env bash
# Regenerates the README's and the guide's figures (docs/figures/*.png) from what trackdyn's own commands
# produce, with the release binary. Run from anywhere: scripts/readme-figures.sh
#
# Each figure is one line below:
#   figure NAME.png PLOT_FILE COMMAND...
# runs COMMAND (once, however many figures it gives) in a scratch folder, where it writes its
# plots, and copies PLOT_FILE from there to docs/figures/NAME.png (a run's plots are named
# after its result file: --out moving.h5 gives moving_bowl.png; the docs' figure names stay). `$bin` is the trackdyn
# binary and `$scenarios` the shipped scenarios folder. To add a figure, add one line; a
# command that needs another's output first (a run before its post-processing) is a
# `step COMMAND...` line before it.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
cargo build --release --quiet
bin="$root/target/release/trackdyn"
scenarios="$root/scenarios"
out="$root/docs/figures"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$out"

declare -A done_commands
step() {
  local key="$*"
  if [ -z "${done_commands[$key]:-}" ]; then
    (cd "$work" && "$@" >/dev/null)
    done_commands[$key]=1
  fi
}
figure() {
  local name=$1 plot=$2
  shift 2
  step "$@"
  cp "$work/$plot" "$out/$name"
  echo "docs/figures/$name  <-  $plot of: ${*//$root\//}"
}

figure impulse_probes.png impulse/impulse_probes.png "$bin" run "$scenarios/impulse_above_sleeper.toml" --out impulse.h5 --plot impulse --force --quiet
figure fig2_time_domain.png harmonic/harmonic_snapshots.png "$bin" run "$scenarios/harmonic_fig2.toml" --out harmonic.h5 --plot harmonic --force --quiet
figure fig4_pad_study.png pad/paper_table1_pad_study.png "$bin" pad-study "$scenarios/paper_table1.toml" --plot pad --force
figure fft_vs_floquet.png validation/plots/cross_impulse_00.png "$bin" validate --quick --report validation
figure moving_load_bowl.png moving/moving_bowl.png "$bin" run "$scenarios/moving_load_80kmh.toml" --out moving.h5 --plot moving --force --quiet
figure impulse_one_rail_probes.png impulse_one_rail/impulse_one_rail_probes.png "$bin" run "$scenarios/impulse_one_rail.toml" --out impulse_one_rail.h5 --plot impulse_one_rail --force --quiet
figure paper_table1_two_rails_receptance.png two_rails/paper_table1_two_rails_receptance.png "$bin" receptance "$scenarios/paper_table1_two_rails.toml" --from 1 --to 2500 --step 1 --plot two_rails --force
figure paper_table1_two_rails_bands.png two_rails/paper_table1_two_rails_bands.png "$bin" bands "$scenarios/paper_table1_two_rails.toml" --plot two_rails --force
figure twins_track_decay_rate_third_octave.png decay/twins_track_decay_rate_third_octave.png "$bin" decay-rate "$scenarios/twins_track.toml" --third-octave --plot decay --force
step "$bin" run "$scenarios/decay_rate_hammer.toml" --out decay_rate_hammer.h5 --force --quiet
figure decay_rate_hammer_decay_rate_third_octave.png decay/decay_rate_hammer_decay_rate_third_octave.png "$bin" decay-rate decay_rate_hammer.h5 --third-octave --to 3000 --plot decay --force
figure transition_envelopes.png transition/transition_envelopes.png "$bin" run "$scenarios/transition_soft_to_stiff.toml" --out transition.h5 --plot transition --force --quiet
figure random_support_fe_receptance.png fe/random_support_fe_receptance.png "$bin" fe-receptance "$scenarios/random_support.toml" --at 0 --from 10 --to 2500 --step 5 --plot fe --force
figure critical_speed.png critical/paper_table1_timoshenko_critical_speed.png "$bin" critical-speed "$scenarios/paper_table1_timoshenko.toml" --plot critical --overwrite
