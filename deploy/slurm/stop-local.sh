#!/usr/bin/env bash
# Stops the one-node cluster of start-local.sh.
set -uo pipefail
pkill -x slurmd
pkill -x slurmctld
pkill -x munged
exit 0
