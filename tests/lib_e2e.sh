# lib_e2e.sh — the preamble every tests/e2e_*.sh sources (not a test
# itself: run_tests.sh runs e2e_*.sh only). Usage, first thing in a script:
#
#   . "$(dirname "$0")/lib_e2e.sh"
#
# It gives the script:
#   EVADYN   the binary under test (default ../evadyn: the scripts run in tests/)
#   here     the tests directory, absolute
#   tmp      a fresh temporary directory, removed at exit (e2e_cleanup; a
#            script with more to stop sets its own EXIT trap and calls it)
#   fails    the count of failed checks
#   ok NAME / bad NAME / skip NAME   one line per check ("ok", "FAIL", "SKIP")
#   check NAME 'SHELL TEST'          ok when the test (eval'd) succeeds, else bad
#   e2e_end NAME                     the closing line; its status is the script's
set -u
EVADYN=${EVADYN:-../evadyn}
here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d)
fails=0

# Directories a test made unreadable or unwritable are removed too.
e2e_cleanup() { chmod -R u+rwx "$tmp" 2>/dev/null; rm -rf "$tmp"; }
trap e2e_cleanup EXIT

ok() { echo "ok   $1"; }
bad() { echo "FAIL $1"; fails=$((fails + 1)); }
skip() { echo "SKIP $1"; }
check() { if eval "$2"; then ok "$1"; else bad "$1"; fi; }

e2e_end() {
    echo "$1: $fails failed"
    [ "$fails" -eq 0 ]
}
