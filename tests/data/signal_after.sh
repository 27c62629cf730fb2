#!/usr/bin/env bash
# usage: signal_after.sh SIGNAL DELAY FILE CMD [ARGS...]
# Runs CMD, waits until FILE exists (a run's first checkpoint, say) or CMD ends, waits DELAY
# seconds more, sends SIGNAL to CMD and exits with CMD's status (128 + signal when it died of
# it), as `timeout --preserve-status` does.  Signalling relative to the first checkpoint
# instead of the start keeps the kill-and-resume tests meaningful on slow or loaded machines.
sig=$1 delay=$2 file=$3
shift 3
"$@" &
pid=$!
while kill -0 "$pid" 2>/dev/null && [ ! -e "$file" ]; do sleep 0.01; done
sleep "$delay"
kill -s "$sig" "$pid" 2>/dev/null
wait "$pid"
