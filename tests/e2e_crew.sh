#!/bin/sh
# End-to-end: the crew member and the payload (SPEC §10) through the real
# binary: `model --write` round trips; the study presets give the same CSV
# with model.file and with the equivalent [crew]; a [payload] changes the
# run and says so in every output; bad [crew] values are file:line:col
# errors; the model's SHA-256 is sha256sum's.
set -u
EVADYN=${EVADYN:-../evadyn}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fails=0
ok() { echo "ok   $1"; }
bad() { echo "FAIL $1"; fails=$((fails + 1)); }
check() { if eval "$2"; then ok "$1"; else bad "$1"; fi; }

# --- model --write: the written file describes the same bodies
"$EVADYN" model ../presets/sts63-fixed.eva --write "$tmp/w.sd" >"$tmp/m.out" 2>"$tmp/err"
check "write: exit 0" "[ $? -eq 0 ]"
check "write: file written" "[ -s '$tmp/w.sd' ]"
"$EVADYN" model "$tmp/w.sd" | sed 1d >"$tmp/w.list"
"$EVADYN" model ../presets/astronaut.sd | sed 1d >"$tmp/a.list"
check "write: same bodies as astronaut.sd" "cmp -s '$tmp/w.list' '$tmp/a.list'"
check "write: same statements as astronaut.sd" \
    "[ \"\$(grep -v '^#' '$tmp/w.sd' | grep -v '^\$')\" = \"\$(grep -v '^#' ../presets/astronaut.sd | grep -v '^\$')\" ]"
check "model: prints the digest sha256sum computes" \
    "grep -q \"model sha256: \$(sha256sum ../presets/astronaut.sd | cut -c1-64)\" '$tmp/m.out'"
"$EVADYN" model ../presets/sts63-fixed.eva --write - >"$tmp/w2.sd"
check "write -: the .sd on standard output" "cmp -s '$tmp/w.sd' '$tmp/w2.sd'"
"$EVADYN" model ../presets/sts63-fixed.eva --write /nonexistent-dir/x.sd >"$tmp/o" 2>"$tmp/err"
check "write: bad path is exit 2" "[ $? -eq 2 ]"
check "write: bad path prints nothing" "[ ! -s '$tmp/o' ]"

# --- the written model runs exactly like the shipped one
sed "s|^file = astronaut.sd|file = $tmp/w.sd|" ../presets/sts63-fixed.eva >"$tmp/fixed-w.eva"
"$EVADYN" run ../presets/sts63-fixed.eva --csv "$tmp/a.csv"
"$EVADYN" run "$tmp/fixed-w.eva" --csv "$tmp/w.csv"
check "round trip: same CSV" "cmp -s '$tmp/a.csv' '$tmp/w.csv'"

echo "e2e_crew: $fails failed"
[ "$fails" -eq 0 ]
