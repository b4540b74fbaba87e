#!/bin/sh
# End-to-end: faults around the files evadyn writes and reads (issue #16).
# Output paths are written through symlinks and checked before the run
# (writable, not an input, not another output); write errors on standard
# output are errors; a signal leaves no temporaries and ends the process
# with 128+signal; FIFOs and devices as inputs are refused without
# blocking; saving keeps a file's mode; control bytes do not reach the
# terminal.
. "$(dirname "$0")/lib_e2e.sh"
cp "$here/../presets/astronaut.sd" "$here/../presets/sts63-fixed.eva" \
    "$here/../presets/sts63-compliant.eva" "$tmp/"
cd "$tmp" || exit 1
F=sts63-fixed.eva
C=sts63-compliant.eva
# a guard so that a regression that blocks fails instead of hanging
T="timeout 20"
# no temporary of an atomic write in directory $1
no_temps() { ! ls -a "$1" | grep -q '^\..*\.......$'; }

# ---- output paths -------------------------------------------------------------
"$EVADYN" run "$F" --csv ref.csv >/dev/null

# a symlink to standard output: the redirect gets the data, the link stays
ln -s /proc/self/fd/1 L
"$EVADYN" run "$F" --csv L >got.csv 2>err.txt
check "--csv LINK-TO-STDOUT > file: exit 0" "[ \$? -eq 0 ]"
check "--csv LINK-TO-STDOUT > file: the redirect holds the CSV" "cmp -s got.csv ref.csv"
check "--csv LINK-TO-STDOUT: the link is still a link" "[ -L L ]"
"$EVADYN" run "$F" --csv /dev/stdout >got2.csv 2>err.txt
check "--csv /dev/stdout > file: the redirect holds the CSV" "cmp -s got2.csv ref.csv && [ -L /dev/stdout ]"
"$EVADYN" run "$F" --csv /dev/stdout | cat >got3.csv
check "--csv /dev/stdout | cat: the pipe gets the CSV" "cmp -s got3.csv ref.csv"

# a symlink to a regular file: the target is replaced, the link kept
mkdir sub
echo old >sub/target.csv
ln -s sub/target.csv link.csv
"$EVADYN" run "$F" --csv link.csv >/dev/null 2>err.txt
check "--csv LINK: written through to the target" "[ -L link.csv ] && cmp -s sub/target.csv ref.csv"
check "--csv LINK: the temporary was in the target's directory" "no_temps sub && no_temps ."
ln -s sub/new.csv dangling.csv
"$EVADYN" run "$F" --csv dangling.csv >/dev/null 2>err.txt
check "--csv DANGLING-LINK: creates the target" "[ -L dangling.csv ] && cmp -s sub/new.csv ref.csv"

# an output that is an input is refused before running, by device and inode
cp "$F" keep.eva
cp keep.eva keep.orig
ln keep.eva hard.eva
ln -s astronaut.sd model-link.csv
for out in keep.eva ./keep.eva hard.eva; do
    "$EVADYN" run keep.eva --csv "$out" >out.txt 2>err.txt
    rc=$?
    check "--csv $out (the scenario): exit 2, scenario intact" \
        "[ $rc -eq 2 ] && cmp -s keep.eva keep.orig && grep -q '^evadyn: $out: .*the scenario' err.txt"
done
cp astronaut.sd astronaut.orig
"$EVADYN" run "$F" --json model-link.csv >out.txt 2>err.txt
check "--json LINK-TO-THE-MODEL: exit 2, model intact" \
    "[ \$? -eq 2 ] && cmp -s astronaut.sd astronaut.orig && grep -q 'its model' err.txt"
"$EVADYN" run "$F" --csv same.csv --json ./same.csv >out.txt 2>err.txt
check "two outputs, one file: exit 2, nothing written" \
    "[ \$? -eq 2 ] && [ ! -e same.csv ] && grep -q 'give each output its own file' err.txt"
"$EVADYN" run "$F" --csv /dev/null --json /dev/null >out.txt 2>err.txt
check "two outputs to /dev/null are fine" "[ \$? -eq 0 ]"

# the other commands that write files refuse their inputs too: a script's
# exports and save (the scenario, its model, the script itself), compare's
# outputs (either scenario, a model; all checked before the runs) and
# model --write over the scenario's model
for c in "csv keep.eva" "json astronaut.sd" "report hard.eva" "csv self.script" \
    "save astronaut.sd" "save self.script"; do
    printf 'load keep.eva\nrun\n%s\n' "$c" >self.script
    cp self.script self.orig
    "$EVADYN" script self.script >out.txt 2>err.txt
    rc=$?
    check "script '$c': exit 2 at line 3, every input intact" \
        "[ $rc -eq 2 ] && cmp -s keep.eva keep.orig && cmp -s astronaut.sd astronaut.orig && cmp -s self.script self.orig && grep -q '^evadyn: self.script:3: .*names the same file as .*refusing to overwrite an input' err.txt"
done
printf 'load keep.eva\nset trajectory.radius 0.1\nsave\nsave copy.eva\n' >self.script
"$EVADYN" script self.script >out.txt 2>err.txt
check "script: save to its own file and a copy still work" \
    "[ \$? -eq 0 ] && grep -q '^radius = 0.1 ' keep.eva && [ -s copy.eva ]"
cp keep.orig keep.eva
ln -f keep.eva hard.eva # (the save replaced keep.eva's inode)
for o in "--json keep.eva" "--json $C" "--gnuplot astronaut.sd" "--report hard.eva"; do
    cp "$C" c.orig
    "$EVADYN" compare keep.eva "$C" $o >out.txt 2>err.txt
    rc=$?
    check "compare $o: exit 2, inputs intact" \
        "[ $rc -eq 2 ] && cmp -s keep.eva keep.orig && cmp -s $C c.orig && cmp -s astronaut.sd astronaut.orig && grep -q 'refusing to overwrite an input' err.txt"
done
rm -f ok.json
"$EVADYN" compare keep.eva "$C" --json ok.json --report /nonexistent/r.html >out.txt 2>err.txt
check "compare: a bad second output is found before the runs, the first not written" \
    "[ \$? -eq 2 ] && [ ! -e ok.json ] && [ ! -s out.txt ] && grep -q '^evadyn: /nonexistent/r.html: ' err.txt"
"$EVADYN" model keep.eva --write astronaut.sd >out.txt 2>err.txt
check "model SCENARIO --write ITS-MODEL: exit 2, model intact" \
    "[ \$? -eq 2 ] && cmp -s astronaut.sd astronaut.orig && grep -q 'its model' err.txt"

# sweep merge: neither a shard nor the scenario the shards name
"$EVADYN" sweep keep.eva --vary trajectory.radius=0.1:0.15:4 --shard 1/2 --csv p1.csv >/dev/null 2>&1
"$EVADYN" sweep keep.eva --vary trajectory.radius=0.1:0.15:4 --shard 2/2 --csv p2.csv >/dev/null 2>&1
cp p1.csv p1.orig
"$EVADYN" sweep merge p1.csv p2.csv --csv p1.csv >out.txt 2>err.txt
check "sweep merge --csv A-SHARD: exit 2, the shard intact" \
    "[ \$? -eq 2 ] && cmp -s p1.csv p1.orig && grep -q 'a shard' err.txt"
"$EVADYN" sweep merge p1.csv p2.csv --gnuplot keep.eva >out.txt 2>err.txt
check "sweep merge --gnuplot THE-SCENARIO: exit 2, the scenario intact" \
    "[ \$? -eq 2 ] && cmp -s keep.eva keep.orig && grep -q \"the shards' scenario\" err.txt"

# every output path is checked before the simulation
rm -f ok.csv
"$EVADYN" run "$F" --csv ok.csv --json /nonexistent/x.json >out.txt 2>err.txt
check "bad second output: exit 2 and the first not written" \
    "[ \$? -eq 2 ] && [ ! -e ok.csv ] && grep -q '^evadyn: /nonexistent/x.json: ' err.txt && no_temps ."

# a name of 250 bytes (NAME_MAX is 255): the temporary must fit as well
long=$(head -c 250 /dev/zero | tr '\000' n)
"$EVADYN" run "$F" --csv "$long" >out.txt 2>err.txt
check "250-byte output name: written" "[ \$? -eq 0 ] && cmp -s '$long' ref.csv && no_temps ."
rm -f "$long"

# ---- standard output write errors -----------------------------------------------
if [ -w /dev/full ]; then
    full() {
        name=$1
        shift
        "$@" >/dev/full 2>err.txt
        rc=$?
        check "$name > /dev/full: exit 2 with one message" \
            "[ $rc -eq 2 ] && [ \$(wc -l <err.txt) -eq 1 ] && grep -q 'write error' err.txt"
    }
    full "run" "$EVADYN" run "$F"
    full "run --csv -" "$EVADYN" run "$F" --csv -
    full "model" "$EVADYN" model astronaut.sd
    full "sweep" "$EVADYN" sweep "$F" --vary trajectory.radius=0.05:0.1:2 --jobs 1
    printf 'load %s\nhelp\n' "$F" >help.script
    full "script" "$EVADYN" script help.script
    full "compare" "$EVADYN" compare "$F" --vs trajectory.radius=0.1
    full "compare --json -" "$EVADYN" compare "$F" --vs trajectory.radius=0.1 --json -
    full "--help" "$EVADYN" run --help
else
    skip "standard output write errors (no /dev/full)"
fi

# ---- signals --------------------------------------------------------------------
# A long run or sweep ended by SIGTERM/SIGHUP: no temporary, status 128+signal.
# (SIGINT is covered by test_fileio: a shell starts background jobs with
# SIGINT ignored, and an ignored signal stays ignored.)
signal_case() {
    name=$1 sig=$2 num=$3
    shift 3
    rm -rf sig && mkdir sig
    "$@" >/dev/null 2>err.txt &
    pid=$!
    i=0
    while [ $i -lt 100 ] && ! ls -a sig | grep -q '^\.'"o.csv"; do sleep 0.1; i=$((i + 1)); done
    kill -"$sig" $pid
    wait $pid
    rc=$?
    check "$name, SIG$sig: exit $((128 + num))" "[ $rc -eq $((128 + num)) ]"
    check "$name, SIG$sig: no temporary left" "[ -z \"\$(ls -A sig)\" ]"
}
long_run="$EVADYN run $C --set trajectory.revolutions=20000 --set output.step=1 --csv sig/o.csv"
long_sweep="$EVADYN sweep $C --vary trajectory.radius=0.05:0.12:50 --vary trajectory.period=5:20:20 --jobs 1 --csv sig/o.csv"
signal_case "run" TERM 15 $long_run
signal_case "run" HUP 1 $long_run
signal_case "sweep" TERM 15 $long_sweep
signal_case "sweep" HUP 1 $long_sweep

# ---- exit codes -------------------------------------------------------------------
# a sweep whose base scenario cannot run at all is bad input, as for run
"$EVADYN" sweep "$F" --set joint.wrist.mode=fixed --vary trajectory.radius=0.05:0.1:3 \
    --csv nocells.csv >out.txt 2>err.txt
check "sweep, no cell can run: exit 2, says why, writes nothing" \
    "[ \$? -eq 2 ] && grep -q 'three driven joints' err.txt && [ ! -e nocells.csv ] && [ ! -s out.txt ]"
# --vary takes what --set takes; the middle of a huge range is finite
"$EVADYN" sweep "$F" --vary trajectory.ramp=1e-320:2e-320:2 --jobs 1 --csv sub.csv >/dev/null 2>err.txt
check "--vary 1e-320 as --set takes it" "[ \$? -eq 0 ] && [ \$(wc -l <sub.csv) -eq 3 ]"
# a .sd with a UTF-8 byte-order mark reads as without
printf '\357\273\277' >bom.sd
cat astronaut.sd >>bom.sd
"$EVADYN" model bom.sd >bom.out 2>err.txt
"$EVADYN" model astronaut.sd >plain.out
sed 1d bom.out >bom.body
sed 1d plain.out >plain.body
check "a .sd with a BOM: the same model" "[ -s plain.body ] && cmp -s bom.body plain.body && [ ! -s err.txt ]"
# endpoint = nosuch: line and column
sed 's/^endpoint = hand /endpoint = nosuch /' "$F" >nosuch.eva
"$EVADYN" run nosuch.eva >out.txt 2>err.txt
check "endpoint = nosuch: FILE:LINE:COL" "[ \$? -eq 2 ] && grep -Eq '^evadyn: nosuch.eva:[0-9]+:[0-9]+: .*nosuch' err.txt"
# the sample limit: the exact count, and the revolutions line when they are to blame
"$EVADYN" run "$F" --set trajectory.period=1 --set output.step=0.0000005 >out.txt 2>err.txt
check "sample limit: says 2000001" "[ \$? -eq 2 ] && grep -q 'needs 2000001 samples; the limit is 2000000' err.txt"
sed 's/^revolutions = 1 /revolutions = 300000 /' "$F" >revs.eva
line=$(grep -n '^revolutions' revs.eva | cut -d: -f1)
"$EVADYN" run revs.eva >out.txt 2>err.txt
check "sample limit from trajectory.revolutions: names its line" \
    "[ \$? -eq 2 ] && grep -q '^evadyn: revs.eva:$line:[0-9]*: trajectory.revolutions = 300000' err.txt"

# ---- FIFOs and devices as inputs --------------------------------------------------
mkfifo in.fifo
sed 's/^file = astronaut.sd/file = in.fifo/' "$F" >fifo-model.eva
$T "$EVADYN" model in.fifo >out.txt 2>err.txt
check "model FIFO: exit 2 at once, says FIFO" "[ \$? -eq 2 ] && grep -q '^evadyn: in.fifo: is a FIFO' err.txt"
$T "$EVADYN" run in.fifo >out.txt 2>err.txt
check "run FIFO: exit 2 at once" "[ \$? -eq 2 ] && grep -q 'FIFO.*regular file' err.txt"
$T "$EVADYN" run fifo-model.eva >out.txt 2>err.txt
check "scenario whose model.file is a FIFO: exit 2 at once" "[ \$? -eq 2 ] && grep -q 'FIFO' err.txt"
printf 'load in.fifo\n' >fifo.script
$T "$EVADYN" script fifo.script >out.txt 2>err.txt
check "script 'load FIFO': exit 2 at once" "[ \$? -eq 2 ] && grep -q '^evadyn: fifo.script:1: .*FIFO' err.txt"
$T "$EVADYN" script in.fifo >out.txt 2>err.txt
check "script FIFO: exit 2 at once" "[ \$? -eq 2 ] && grep -q 'FIFO' err.txt"
$T "$EVADYN" model /dev/zero >out.txt 2>err.txt
check "model /dev/zero: exit 2, a character device" "[ \$? -eq 2 ] && grep -q 'character device' err.txt"
$T "$EVADYN" sweep merge in.fifo >out.txt 2>err.txt
check "sweep merge FIFO: exit 2 at once" "[ \$? -eq 2 ] && grep -q '^evadyn: in.fifo: is a FIFO' err.txt"
$T "$EVADYN" sweep in.fifo --vary trajectory.radius=0.1:0.2:2 >out.txt 2>err.txt
check "sweep FIFO: exit 2 at once" "[ \$? -eq 2 ] && grep -q 'FIFO' err.txt"
$T "$EVADYN" compare in.fifo --vs trajectory.radius=0.1 >out.txt 2>err.txt
check "compare FIFO: exit 2 at once" "[ \$? -eq 2 ] && grep -q 'FIFO' err.txt"

# ---- saving keeps mode and owner --------------------------------------------------
cp "$F" private.eva
chmod 600 private.eva
owner=$(stat -c %u:%g private.eva)
printf 'load private.eva\nset trajectory.radius 0.1\nsave\n' >save.script
"$EVADYN" script save.script >out.txt 2>err.txt
check "save keeps mode 600" "[ \$? -eq 0 ] && [ \$(stat -c %a private.eva) = 600 ] && grep -q 'radius = 0.1' private.eva"
check "save keeps the owner" "[ \$(stat -c %u:%g private.eva) = $owner ]"
chmod 640 ref.csv
"$EVADYN" run "$F" --csv ref.csv >/dev/null 2>&1
check "an output keeps its mode 640" "[ \$(stat -c %a ref.csv) = 640 ]"
# as root, another user's file keeps its owner too
if [ "$(id -u)" -eq 0 ] && id nobody >/dev/null 2>&1; then
    chown nobody private.eva
    "$EVADYN" script save.script >out.txt 2>err.txt
    check "root's save keeps another user's file theirs" \
        "[ \$? -eq 0 ] && [ \$(stat -c %U private.eva) = nobody ] && [ \$(stat -c %a private.eva) = 600 ]"
fi
# a read-only file is not replaced (a rename over it would need only the
# directory's permission); as root, checked as nobody
as_user=""
if [ "$(id -u)" -eq 0 ]; then
    if id nobody >/dev/null 2>&1 && command -v setpriv >/dev/null 2>&1; then
        as_user="setpriv --reuid=nobody --regid=$(id -g nobody) --clear-groups"
    fi
fi
if [ "$(id -u)" -ne 0 ] || [ -n "$as_user" ]; then
    mkdir ro && cp "$F" astronaut.sd ro/ && echo old >ro/ro.csv
    printf 'load %s\nset trajectory.radius 0.1\nsave\n' "$F" >ro/save.script
    chmod 444 ro/ro.csv ro/"$F"
    [ -n "$as_user" ] && chown -R nobody ro
    (cd ro && $as_user "$EVADYN" run "$F" --csv ro.csv) >out.txt 2>err.txt
    check "--csv READ-ONLY-FILE: exit 2, the file as it was" \
        "[ \$? -eq 2 ] && [ \$(cat ro/ro.csv) = old ] && grep -q 'read-only file is not replaced' err.txt"
    (cd ro && $as_user "$EVADYN" script save.script) >out.txt 2>err.txt
    check "save of a read-only scenario: exit 2, the file as it was" \
        "[ \$? -eq 2 ] && cmp -s ro/$F $F && grep -q 'save.script:3: .*read-only' err.txt"
else
    skip "read-only outputs (root without setpriv or nobody)"
fi

# ---- text that leaves the program ---------------------------------------------------
printf 'load %s\nfrob\033]0;pwned\007\n' "$F" >esc.script
"$EVADYN" script esc.script >out.txt 2>err.txt
check "control bytes from a script are escaped in messages" \
    "[ \$? -eq 2 ] && ! grep -q \"\$(printf '\\033')\" err.txt && grep -q 'frob\\\\x1b]0;pwned\\\\x07' err.txt"

# invalid UTF-8 in a name is bad input (names reach CSV, JSON and plot
# titles), shown as '?' in the message
sed "s/^name = .*/name = a$(printf '\377')$(printf '\303\251')b/" "$F" >utf.eva
"$EVADYN" run utf.eva --json utf.json >/dev/null 2>err.txt
rc=$?
check "invalid UTF-8 in a name: exit 2 at the value, nothing written" \
    "[ $rc -eq 2 ] && grep -q \"^evadyn: utf.eva:\$(grep -an '^name = ' utf.eva | cut -d: -f1):8: .*got 'a?\$(printf '\\303\\251')b'\" err.txt && [ ! -e utf.json ]"
# a file path may hold any bytes: it comes out of the JSON as U+FFFD
if command -v python3 >/dev/null 2>&1; then
    sdname="a$(printf '\377')b$(printf '\355\240\200').sd"
    cp astronaut.sd "$sdname"
    "$EVADYN" run "$F" --set "model.file=$PWD/$sdname" --json utf.json >/dev/null 2>err.txt
    if python3 -c 'import json,sys; d=json.load(open(sys.argv[1], encoding="utf-8")); sys.exit(not d["inputs"]["model"]["path"].endswith("a\ufffdb\ufffd\ufffd\ufffd.sd"))' utf.json; then
        ok "invalid UTF-8 in a path: valid JSON with U+FFFD"
    else
        bad "invalid UTF-8 in a path: valid JSON with U+FFFD"
    fi
else
    skip "invalid UTF-8 in JSON (no python3)"
fi

e2e_end e2e_faults
