# Sourced by the reference scripts (mitsuba-reference.sh, filament-reference.sh): makes the
# virtual environment a reference renderer's Python runs in, once, from PyPI.
#
#   reference_venv NAME VENV CHECK LABEL PACKAGE...
#
# NAME is the calling script's name for its messages, VENV the environment's folder, CHECK a
# Python statement that succeeds only when the environment is usable (imports and pinned
# versions), LABEL what is installed, in words. When CHECK fails it makes VENV with python3 -m
# venv and pip-installs the packages (the log in VENV/pip-install.log), then checks again; any
# failure is one error line and exit 1. Later runs reuse the environment as it is.
reference_venv() {
    local name=$1 venv=$2 check=$3 label=$4
    shift 4
    local py="$venv/bin/python"
    if [ -x "$py" ] && "$py" -c "$check" >/dev/null 2>&1; then return 0; fi
    command -v python3 >/dev/null 2>&1 || { echo "$name: error: python3 not found" >&2; exit 1; }
    mkdir -p "$(dirname "$venv")"
    if ! python3 -m venv "$venv" >/dev/null 2>&1; then
        echo "$name: error: 'python3 -m venv $venv' failed (is the python3-venv package installed?)" >&2
        exit 1
    fi
    local log="$venv/pip-install.log"
    echo "$name: installing $label into $venv (once)" >&2
    if ! "$py" -m pip install --disable-pip-version-check "$@" >"$log" 2>&1; then
        echo "$name: error: pip install $* failed (see $log)" >&2
        exit 1
    fi
    if ! "$py" -c "$check" >/dev/null 2>&1; then
        echo "$name: error: $venv has no working $label after pip install (see $log)" >&2
        exit 1
    fi
}
