#!/usr/bin/env bash
# The README's table of tuned gains (section "Tuned gains for orders 2 to 6"): for r = 2..6 and
# kappa = -1/(r+1), Hong's law and the modified law (c = 1), the methods of `hosm tune` with
# their default options (the joint method with a 300 s budget per run; METHODS=weighted for the
# stage-weighted induction, whose gains cell also lists the stage weights a of its V_a). Prints a Markdown table
# on stdout and keeps each run's JSON (and its stderr) in OUT_DIR.
#
#   [JOINT_OPTS=...] [LAWS=...] [METHODS=...] app/tuning/gains_table.sh [HOSM_BINARY] [OUT_DIR] [ORDERS]
#   defaults: JOINT_OPTS="--time-budget 300" (extra options of the joint runs), LAWS="hong hm",
#   METHODS="joint induction", build/app/hosm, renders/gains-table, "2 3 4 5 6"; REUSE=1 does not
#   run what OUT_DIR already holds (a non-empty JSON), it only formats it again.
# The README's rows for r >= 4 were made with JOINT_OPTS="--max-evaluations N --time-budget T"
# as the README says (the table's header line is printed once per call: drop the repeats).
#
# An optional maintainer tool (not part of the build or the tests); jq is in the Makefile's PACKAGES.
#
# Takes about 35 min on 2 cores (r = 5, 6 use their budgets). The numbers are what
# `hosm tune` prints: gains, l_r, the peak |u| on {V = 1} and the sampled C of the dense re-check
# (20000 + surface points, the same yardstick for both methods), the interval check's verdict
# and bounds (run for r <= 4; at r = 4 within its box budget), the level-set points evaluated and
# the wall time.
set -euo pipefail
hosm=${1:-build/app/hosm}
dir=${2:-renders/gains-table}
orders=${3:-"2 3 4 5 6"}
read -r -a joint_opts <<<"${JOINT_OPTS:---time-budget 300}"
laws=${LAWS:-"hong hm"}
methods=${METHODS:-"joint induction"}
mkdir -p "$dir"
echo "| r | law | method | outcome | gains l_1..l_r | l_r | peak \|u\| on {V = 1} | C (sampled) | interval check | points | time [s] |"
echo "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"
for r in $orders; do
  for law in $laws; do
    for method in $methods; do
      base="$dir/$law-r$r-$method"
      extra=()
      [ "$method" = joint ] && extra=("${joint_opts[@]}")
      set +e
      code=0
      if [ -z "${REUSE:-}" ] || [ ! -s "$base.json" ]; then
        "$hosm" tune --method "$method" --law "$law" --r "$r" --kappa "-1/$((r + 1))" "${extra[@]}" >"$base.json" 2>"$base.err"
        code=$?
      fi
      set -e
      if [ ! -s "$base.json" ]; then
        echo "| $r | $law | $method | error (exit $code): $(tail -n 1 "$base.err") | | | | | | | |"
        continue
      fi
      # The fields, separated by "|" (tabs would collapse when empty), then formatted by printf (%.4g).
      IFS="|" read -r ok kreached stage verdict clo cup csamp lr peak samples secs gains weights message < <(jq -r '
        (.per_kappa[0] // {}) as $p | ($p.interval_check // {}) as $iv
        | [ .ok, (.kappa_reached // ""), (.failed_stage // ""), ($iv.verdict // "—"), ($iv.C_lower // ""), ($iv.C_upper // ""),
            ($p.C_sampled // ""), (.l_r // ""), (.peak_abs_u_on_unit_level // ""), .samples, .seconds, (.gains | map(tostring) | join(" ")),
            ((.stage_weights // []) | map(tostring) | join(" ")), (.message // "" | gsub("[|]"; "/")) ]
        | map(tostring) | join("|")' "$base.json")
      [ "$ok" = true ] || [ "$peak" != 0 ] || peak=""  # a failed induction reports no peak
      f() { if [ -z "$1" ] || [ "$1" = null ]; then printf -- "—"; else printf "%.4g" "$1"; fi; }
      if [ "$ok" = true ]; then outcome="certified (sampled)"; [ "$verdict" = proved ] && outcome="$outcome, proved"
      elif [ "$method" = joint ]; then outcome="stopped at kappa = $(f "$kreached")"
      elif [ "$method" = weighted ]; then outcome="fails: $message"
      else outcome="fails at stage ${stage:-?}"; fi
      case "$verdict" in
        proved|undecided) iv="$verdict [$(f "$clo"), $(f "$cup")]" ;;
        *) iv="$verdict" ;;
      esac
      gtext=""
      for x in $gains; do gtext="$gtext${gtext:+, }$(f "$x")"; done
      wtext=""
      for x in $weights; do wtext="$wtext${wtext:+, }$(f "$x")"; done
      [ -n "$wtext" ] && gtext="$gtext); a = ($wtext"
      echo "| $r | $law | $method | $outcome | ($gtext) | $(f "$lr") | $(f "$peak") | $(f "$csamp") | $iv | $samples | $(printf "%.1f" "$secs") |"
    done
  done
done
