#!/usr/bin/env bash
# Tests of run.sh itself (not of CAN: that is smoke.sh): exit status passing, separate and complete
# stdout/stderr, the environment pass-through and its quoting, the writable share, and the failure
# paths (command not found, timeout, kernel panic, wrong use). Boots the guest 8 times (~1 min).
# Prints "selftest: N passed, N failed"; exits non-zero on failure.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
run="$here/run.sh"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
cd "$repo"

passed=0
failed=0
check() {  # check NAME CONDITION-STATUS
    if [[ "$2" == 0 ]]; then echo "  ok   $1"; passed=$((passed + 1)); else echo "  FAIL $1"; failed=$((failed + 1)); fi
}
# go NAME ARGS...: run run.sh with ARGS; leaves $tmp/out, $tmp/err and $rc.
go() {
    local name="$1"; shift
    echo "--- $name"
    rc=0
    "$run" "$@" > "$tmp/out" 2> "$tmp/err" || rc=$?
}
has() { grep -q -- "$2" "$tmp/$1"; echo $?; }

go "exit status" -- sh -c 'echo to-stdout; echo to-stderr >&2; exit 3'
check "exit status 3 passed through" "$([[ $rc == 3 ]]; echo $?)"
check "stdout on stdout" "$([[ "$(cat "$tmp/out")" == to-stdout ]]; echo $?)"
check "stderr on stderr" "$(has err '^to-stderr$')"

# shellcheck disable=SC2016  # $HOME is meant literally
go "without --, arguments kept" sh -c 'printf "[%s]" "$@"' x 'a b' "c'd" '$HOME' ''
check "arguments quoted" "$([[ "$(cat "$tmp/out")" == "[a b][c'd][\$HOME][]" ]]; echo $?)"

# shellcheck disable=SC2016  # the $ are meant for the guest's shell
HEXAPOD_TEST_VALUE=$'it\'s "q" $HOME `x`\nline 2' NOT_PASSED_VAR=1 \
    go "environment" -- sh -c 'printf "%s" "$HEXAPOD_TEST_VALUE"; echo; echo "np=${NOT_PASSED_VAR-unset} guest=$VCANVM_GUEST pwd=$PWD"'
check "HEXAPOD_* value passed exactly" "$([[ "$(head -n2 "$tmp/out")" == $'it\'s "q" $HOME `x`\nline 2' ]]; echo $?)"
check "other variables not passed, VCANVM_GUEST=1, same cwd" \
    "$([[ "$(sed -n 3p "$tmp/out")" == "np=unset guest=1 pwd=$repo" ]]; echo $?)"

marker="build/vcan-vm/selftest-$$.txt"
go "writable share, big output" -- sh -c "echo written-in-guest > $marker; seq 1 200000"
check "file written in the guest is on the host" "$([[ "$(cat "$marker" 2>/dev/null)" == written-in-guest ]]; echo $?)"
rm -f "$marker"
check "200000 lines of stdout complete" "$([[ "$(seq 1 200000 | cmp - "$tmp/out" >/dev/null; echo $?)" == 0 ]]; echo $?)"

go "command not found" -- no-such-command-xyz
check "exit status 127 and a message" "$([[ $rc == 127 ]] && grep -q 'command not found in the guest: no-such-command-xyz' "$tmp/err"; echo $?)"

go "timeout" --timeout 20 -- sleep 100
check "exit status 124 and a TIMEOUT message" "$([[ $rc == 124 ]] && grep -q '^vcan-vm: TIMEOUT' "$tmp/err"; echo $?)"

go "kernel panic" -- sh -c 'echo c > /proc/sysrq-trigger; sleep 30'
check "exit status 125 and a panic message" "$([[ $rc == 125 ]] && grep -q '^vcan-vm: guest kernel panic' "$tmp/err"; echo $?)"

go "boot failure (too little memory for the initramfs)" --mem 1 -- true
check "exit status 125 and a boot failure message" "$([[ $rc == 125 ]] && grep -q '^vcan-vm: boot failure' "$tmp/err"; echo $?)"

go "wrong use" --timeout
check "exit status 2" "$([[ $rc == 2 ]]; echo $?)"

echo "selftest: $passed passed, $failed failed"
((failed == 0))
