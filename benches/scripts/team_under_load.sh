#!/usr/bin/env bash
# The team under an artificial background load (BENCHMARKS.md, "Threads
# under load"): two `hfdem` binaries timed alternately with
# `hfdem bench --cases 2 --steps 300 --repeats 3` (one and two threads),
# eight rounds each idle, beside one busy loop and beside two.
# Usage: team_under_load.sh OLD_HFDEM NEW_HFDEM OUT.txt
# Each output line: condition binary round threads fastest median.
set -u
old=$1 new=$2 out=$3
: >"$out"
for cond in idle load1 load2; do
  pids=""
  if [ "$cond" != idle ]; then
    for _ in $(seq "${cond#load}"); do
      sh -c 'while :; do :; done' &
      pids="$pids $!"
    done
    sleep 1
  fi
  for round in 1 2 3 4 5 6 7 8; do
    for v in old new; do
      if [ "$v" = old ]; then bin=$old; else bin=$new; fi
      "$bin" bench --cases 2 --steps 300 --repeats 3 2>&1 |
        awk -v c="$cond" -v v="$v" -v r="$round" '$1=="2"{print c, v, r, $4, $7, $8}' >>"$out"
    done
  done
  # shellcheck disable=SC2086
  [ -n "$pids" ] && kill $pids
done
