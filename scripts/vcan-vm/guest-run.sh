#!/bin/sh
# Runs inside the guest, chrooted into the host's root, under the host's own /bin/sh, with an
# empty environment (init.sh uses env -i). run.sh copies it into the per-run folder, which the
# guest sees at /run/vcanvm together with:
#   env   "export NAME='value'" lines: the host variables passed through (see run.sh)
#   cmd   "vcanvm_cwd='...'" and "set -- 'arg0' 'arg1' ...": the working directory and the command
# Its exit status is the command's (127: not found, 126: not executable, 125: no such directory).

# shellcheck source=/dev/null
. /run/vcanvm/env
# shellcheck source=/dev/null
. /run/vcanvm/cmd

# shellcheck disable=SC2154  # vcanvm_cwd is set by the cmd file
cd "$vcanvm_cwd" 2>/dev/null || {
    echo "vcan-vm: cannot enter the working directory $vcanvm_cwd in the guest" >&2
    exit 125
}

# Clearer messages than the shell's own for a command that cannot be run.
case "$1" in
    */*)
        if [ ! -e "$1" ]; then
            echo "vcan-vm: command not found in the guest: $1" >&2
            case "$1" in
                /tmp/*) echo "vcan-vm: (the guest's /tmp is its own empty tmpfs: host files under /tmp are not visible)" >&2 ;;
            esac
            exit 127
        elif [ -d "$1" ] || [ ! -x "$1" ]; then
            echo "vcan-vm: not an executable file: $1" >&2
            exit 126
        fi
        ;;
    *)
        if ! command -v "$1" >/dev/null 2>&1; then
            echo "vcan-vm: command not found in the guest: $1 (PATH=$PATH)" >&2
            exit 127
        fi
        ;;
esac

exec "$@"
