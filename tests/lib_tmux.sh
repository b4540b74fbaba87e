# lib_tmux.sh — what the explorer's e2e scripts share, sourced after
# lib_e2e.sh: `. "$here/lib_tmux.sh"`. Skips the script (exit 0) when tmux
# is missing; otherwise gives
#   EVADYN    made absolute (the pane's shell runs in $tmp)
#   T ARGS    tmux on a private server (socket in $tmp), killed at exit
#   lang      C.UTF-8 when the machine has it, else C
#   check     as lib_e2e's, and a failure prints the last screen
#   screen                    the pane's text into $tmp/screen
#   wait_for PATTERN [TENTHS] poll the pane until grep finds PATTERN
#   wait_gone PATTERN [TENTHS] ... until it is gone
#   wait_shell                until the explorer exited and the shell is back
#   wait_until CMD [TENTHS]   poll until the shell command CMD succeeds
if ! command -v tmux >/dev/null 2>&1; then
    echo "SKIP $(basename "$0" .sh): tmux is not installed"
    exit 0
fi
case $EVADYN in /*) ;; *) EVADYN=$(cd "$(dirname "$EVADYN")" && pwd)/$(basename "$EVADYN") ;; esac
# a private server (socket name) in a private directory, removed at the end
TMUX_TMPDIR=$tmp
export TMUX_TMPDIR
unset TMUX
sock=evadyn-$(basename "$0" .sh)-$$
T() { tmux -L "$sock" "$@"; }
trap 'T kill-server >/dev/null 2>&1; e2e_cleanup' EXIT
check() { if eval "$2"; then ok "$1"; else bad "$1"; echo "---- screen:"; cat "$tmp/screen"; echo "----"; fi; }

lang=C
if locale -a 2>/dev/null | grep -qi '^c\.utf-\{0,1\}8$'; then lang=C.UTF-8; fi

screen() { T capture-pane -p -t e2e >"$tmp/screen" 2>/dev/null; }
wait_until() {
    i=0
    while [ "$i" -lt "${2:-60}" ]; do
        eval "$1" && return 0
        sleep 0.1
        i=$((i + 1))
    done
    return 1
}
wait_for() { wait_pat=$1; wait_until 'screen; grep -q -- "$wait_pat" "$tmp/screen"' "${2:-60}"; }
wait_gone() { wait_pat=$1; wait_until 'screen; ! grep -q -- "$wait_pat" "$tmp/screen"' "${2:-60}"; }
wait_shell() {
    wait_until 'c=$(T display-message -p -t e2e "#{pane_current_command}" 2>/dev/null)
                [ "$c" = sh ] || [ "$c" = dash ] || [ "$c" = bash ]' 100
}
