#!/bin/sh
# The launcher of PROGRAM (bsr_passive_openmp) runs it with OpenMP's passive wait policy, and
# leaves a policy the user set alone. libgomp prints the policy it took, and the spin count
# that follows from it, under OMP_DISPLAY_ENV=verbose.
#   openmp_wait_policy.sh PROGRAM [ARGS...]
set -u
unset OMP_WAIT_POLICY BSR_SET_OMP_WAIT_POLICY
out=$(OMP_DISPLAY_ENV=verbose "$@" 2>&1)
echo "$out" | grep -q "GOMP_SPINCOUNT = '0'" || {
  echo "FAIL: $1 without OMP_WAIT_POLICY spins:"; echo "$out" | grep -i "wait_policy\|spincount"; exit 1; }
out=$(OMP_WAIT_POLICY=active OMP_DISPLAY_ENV=verbose "$@" 2>&1)
echo "$out" | grep -q "OMP_WAIT_POLICY = 'ACTIVE'" || {
  echo "FAIL: $1 overrode the user's OMP_WAIT_POLICY=active:"; echo "$out" | grep -i "wait_policy"; exit 1; }
echo "$1: passive by default (spin count 0), the user's policy kept"
