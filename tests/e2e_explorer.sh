#!/bin/sh
# End-to-end: the ncurses explorer driven in a headless tmux (SPEC §6):
# the table shows, key edits and `:set` change the results, `?` help,
# the sweep view, a too-small terminal and back, save/export, quit with and without unsaved
# edits, SIGTERM and Ctrl-C, NO_COLOR, and a sane terminal after every exit.
# Skips (exit 0) only when tmux is not installed.
. "$(dirname "$0")/lib_e2e.sh"
. "$here/lib_tmux.sh"

# the scenario and its model in a scratch directory (the explorer saves and
# exports there)
cp "$here/../presets/sts63-fixed.eva" "$here/../presets/astronaut.sd" "$tmp/"
scn=$tmp/sts63-fixed.eva

# the terminal is sane: canonical mode and echo are on again
tty_sane() {
    rm -f "$tmp/stty"
    T send-keys -t e2e "stty -a >$tmp/stty.tmp; mv $tmp/stty.tmp $tmp/stty" Enter
    i=0
    while [ ! -f "$tmp/stty" ] && [ "$i" -lt 50 ]; do sleep 0.1; i=$((i + 1)); done
    [ -f "$tmp/stty" ] && grep -q '[^-]icanon' "$tmp/stty" && grep -q '[^-]echo ' "$tmp/stty" &&
        ! grep -q -- '-icanon' "$tmp/stty" && ! grep -q -- ' -echo ' "$tmp/stty"
}
launch() { # launch [ENV=VALUE ...]: start the explorer in the pane, pid in $tmp/pid
    rm -f "$tmp/pid"
    T send-keys -t e2e "cd $tmp && $* sh -c 'echo \$\$ >$tmp/pid; exec \"$EVADYN\" \"$scn\"'" Enter
}

# --- not a terminal: a clear message and status 2
"$EVADYN" "$scn" </dev/null >"$tmp/out" 2>"$tmp/err"
rc=$?
check "no terminal: exit 2" "[ $rc -eq 2 ]"
check "no terminal: says to use evadyn run" "grep -q \"needs a terminal; use 'evadyn run'\" '$tmp/err'"

if ! T -f /dev/null new-session -d -s e2e -x 120 -y 40 -c "$tmp" \
    "env LANG=$lang LC_ALL= TERM=screen PS1='e2e\$ ' sh"; then
    echo "FAIL tmux cannot start a server"
    exit 1
fi
T set-option -g -t e2e status off >/dev/null 2>&1

# --- opens and shows the limit table
launch
check "opens: limit table" "wait_for 'Limits'"
check "opens: joint rows" "wait_for '6 wrist' && grep -q '1 ankle' '$tmp/screen'"
check "opens: run status on the status line" "grep -q 'run [0-9]* ms' '$tmp/screen'"
check "opens: colours in use" "T capture-pane -p -e -t e2e | grep -q \"\$(printf '\\033')\\[\\([0-9]*;\\)*[34][0-7]m\""
wrist0=$(grep '6 wrist' "$tmp/screen")

# --- an edit with keys: the radius row is selected; three small nudges down
T send-keys -t e2e - - -
check "keys: radius nudged to 0.135" "wait_for 'radius  *0.135 m'"
check "keys: marked modified" "grep -q '\[modified\]' '$tmp/screen'"
wrist1=$(grep '6 wrist' "$tmp/screen")
check "keys: results changed" "[ \"\$wrist0\" != \"\$wrist1\" ]"

# --- an edit with the command line
T send-keys -t e2e : 'set trajectory.radius 0.05' Enter
check ":set: radius shows 0.05" "wait_for 'radius  *0.05 m'"
wrist2=$(grep '6 wrist' "$tmp/screen")
check ":set: results changed" "[ \"\$wrist1\" != \"\$wrist2\" ]"

# --- inline edit with Enter
T send-keys -t e2e Enter C-u 0.08 Enter
check "enter: radius typed in" "wait_for 'radius  *0.08 m'"

# --- undo goes back to 0.05, redo to 0.08
T send-keys -t e2e u
check "undo: radius 0.05 again" "wait_for 'radius  *0.05 m'"
T send-keys -t e2e U
check "redo: radius 0.08 again" "wait_for 'radius  *0.08 m'"

# --- a bad value is refused with a message and changes nothing
T send-keys -t e2e : 'set trajectory.radius banana' Enter
check "bad value: error shown" "wait_for 'trajectory.radius'"
check "bad value: radius unchanged" "wait_for 'radius  *0.08 m'"

# --- help
T send-keys -t e2e '?'
check "help: shown" "wait_for 'evadyn explorer help'"
check "help: lists keys" "grep -q 'cycle the joint' '$tmp/screen' && grep -q 'undo' '$tmp/screen'"
T send-keys -t e2e q
check "help: closed again" "wait_gone 'evadyn explorer help' && wait_for 'Limits'"

# --- the sweep view: mark radius and period, open the map, new ranges, use
# a cell, undo it
T send-keys -t e2e v j v
check "sweep: keys marked" "wait_for 'radius across, trajectory.period down'"
check "sweep: marks in the margin" "grep -q '^1radius' '$tmp/screen' && grep -q '^2period' '$tmp/screen'"
T send-keys -t e2e S
check "sweep: map shown" "wait_for 'Sweep: trajectory.radius across' && wait_for '[0-9]* cells, [0-9]* jobs'"
# the cells and the cursor's description come as the cells are computed:
# waited for (a loaded machine takes longer), not read off the first screen
check "sweep: map has cells" "wait_until 'screen; grep -Eq \"^ +[0-9.]+  ([.XF?] )+\" \"\$tmp/screen\"' 200"
check "sweep: the cursor's cell described" "wait_for 'trajectory.radius = .*, trajectory.period = .*: ' 200"
T send-keys -t e2e '?'
check "sweep: ? lists the sweep view's keys" "wait_for 'Sweep view (S)' && grep -q 'edit the ranges' '$tmp/screen'"
T send-keys -t e2e q
check "sweep: help closed, map again" "wait_for 'Sweep: trajectory.radius across' && wait_gone 'evadyn explorer help'"
T send-keys -t e2e r C-u 'trajectory.radius=0.02:0.06:3 trajectory.period=10:20:2' Enter
check "sweep: new ranges run" "wait_for ' 6 cells, '"
check "sweep: boundary beside each row" "grep -Eq '^ +(10|20)  ([.XF?] ){3} +([0-9.]+|none)' '$tmp/screen'"
T send-keys -t e2e b
check "sweep: b finds the boundary by bisection" \
    "wait_for '[0-9] of 6 cells (boundary by bisection' && grep -Eq '^ +(10|20)  .* +([0-9.]+|none)\$' '$tmp/screen'"
T send-keys -t e2e b
check "sweep: b again runs the whole map" "wait_for ' 6 cells, '"
T send-keys -t e2e g
check "sweep: map exported" "wait_for 'wrote the map.s gnuplot script' && grep -q 'gnuplot script of a sweep' '$tmp/sts63-fixed-sweep.gp'"
T send-keys -t e2e c
check "sweep: cells exported" "wait_for 'wrote the map.s cells' && [ \$(wc -l < '$tmp/sts63-fixed-sweep.csv') -eq 7 ]"
T send-keys -t e2e Enter
check "sweep: cell used" "wait_for 'from the sweep' && wait_for 'Limits' && wait_for 'radius  *0.06 m'"
T send-keys -t e2e u u
check "sweep: undone" "wait_for 'radius  *0.08 m'"
T send-keys -t e2e k

# --- a slow run (a very stiff compliant ankle under a tight rtol: seconds of
# integrator steps; the stiffness stays below the bound the tolerances allow)
# stops at a key press, with the samples so far; undo runs the edits away
T send-keys -t e2e : 'set solver.rtol 1e-12' Enter
wait_for 'done: set solver.rtol' >/dev/null
T send-keys -t e2e : 'set joint.ankle.mode compliant' Enter
wait_for 'done: set joint.ankle.mode' >/dev/null
T send-keys -t e2e : 'set joint.ankle.stiffness 9e9' Enter
wait_for 'running' 20 >/dev/null
T send-keys -t e2e x
check "stop: a key stops a slow run" "wait_for 'stopped before the end' 15"
T send-keys -t e2e u u u
check "stop: undo runs again" "wait_for '1 ankle  *fixed' && wait_for 'EXCEEDED run\\|ok run' && wait_gone 'stopped before the end'"

# --- a tiny terminal and back
T resize-window -t e2e -x 40 -y 10
check "tiny: too-small message" "wait_for 'terminal too small'"
check "tiny: says the sizes" "grep -q 'need 80x24, have 40x10' '$tmp/screen'"
T resize-window -t e2e -x 120 -y 40
check "resize back: screen again" "wait_for 'Limits' && wait_gone 'terminal too small'"
T resize-window -t e2e -x 80 -y 24
check "80x24: table fits" "wait_for '6 wrist' && grep -q 'radius' '$tmp/screen'"
T resize-window -t e2e -x 120 -y 40
wait_for 'Limits' >/dev/null

# --- quit with unsaved edits: asks; n stays
T send-keys -t e2e q
check "quit: asks about unsaved edits" "wait_for 'unsaved edits'"
T send-keys -t e2e n
check "quit n: still open" "wait_for 'not quitting' && wait_for 'Limits'"

# --- save asks before overwriting the opened file
T send-keys -t e2e s
check "save: asks before overwriting" "wait_for 'overwrite'"
T send-keys -t e2e y
check "save: says where" "wait_for 'saved to $scn'"
check "save: file has the edit" "grep -q '^radius = 0.08' '$scn'"
check "save: comments kept" "grep -q '# deg, plantarflexion (study)' '$scn'"
check "save: no longer modified" "wait_gone '\[modified\]'"

# --- exports go to the current directory, named after the scenario
T send-keys -t e2e g
check "export gnuplot: status" "wait_for 'wrote gnuplot script'"
check "export gnuplot: file" "[ -s '$tmp/sts63-fixed.gp' ]"
T send-keys -t e2e c
check "export csv: status" "wait_for 'wrote time series'"
check "export csv: file" "head -n 1 '$tmp/sts63-fixed.csv' | grep -q '^t_s,'"
# --- exporting again asks before overwriting; n keeps the file, y writes
echo keep >"$tmp/sts63-fixed.gp"
T send-keys -t e2e g
check "export again: g asks before overwriting" "wait_for 'sts63-fixed.gp exists; overwrite'"
T send-keys -t e2e n
check "export again: n keeps the file" "wait_for 'not written' && [ \"\$(cat '$tmp/sts63-fixed.gp')\" = keep ]"
T send-keys -t e2e c
check "export again: c asks before overwriting" "wait_for 'sts63-fixed.csv exists; overwrite'"
T send-keys -t e2e y
check "export again: y writes" "wait_for 'wrote time series'"
# --- e lists the messages given so far, newest first, with times
T send-keys -t e2e e
check "e: message log" "wait_for 'Messages, newest first' && grep -q '[0-9][0-9]:[0-9][0-9]:[0-9][0-9]  wrote time series' '$tmp/screen' && grep -q 'not written' '$tmp/screen' && grep -q 'saved to' '$tmp/screen'"
T send-keys -t e2e q
wait_gone 'Messages, newest first' >/dev/null

# --- b pins a baseline; after an edit the table shows the differences, the
# trace overlays it with a legend, the header says what differs; re-runs
# keep it; undo and b again clear it
T send-keys -t e2e b
check "baseline: pinned" "wait_for 'baseline pinned' && grep -q 'base: same parameters' '$tmp/screen'"
T send-keys -t e2e : 'set trajectory.radius 0.1' Enter
check "baseline: header names the edit" "wait_for 'base: radius=0.08, now 0.1'"
check "baseline: delta column" "grep -q 'Δτ pk' '$tmp/screen' && grep '6 wrist' '$tmp/screen' | grep -q '[+-][0-9][0-9.]* *[+-0][0-9.]* *$'"
check "baseline: trace legend" "grep -q '┄ baseline' '$tmp/screen'"
T send-keys -t e2e : 'set trajectory.radius 0.09' Enter
check "baseline: survives a re-run" "wait_for 'base: radius=0.08, now 0.09'"
T send-keys -t e2e u u b
check "baseline: b clears it" "wait_for 'baseline cleared' && wait_gone 'Δτ pk' && ! grep -q 'base:' '$tmp/screen'"
check "baseline: undone to the saved radius" "wait_for 'radius  *0.08 m' && wait_gone '\[modified\]'"

# --- a few more keys: panes, joint selection, trace quantity, cursor, play
T send-keys -t e2e Tab Up t t Right Right L
check "keys: trace shows velocity" "wait_for 'velocity deg/s'"
check "keys: cursor moved" "wait_for 't=[1-9][0-9.]* s'"
T send-keys -t e2e ' '
check "play: playing" "wait_for 'playing'"
T send-keys -t e2e ' '
check "pause: stopped" "wait_gone 'playing'"
# the %-of-strength trace (t cycles on from velocity) with its 100 % line,
# and the load column, which needs a wider terminal
T send-keys -t e2e t t
check "keys: trace shows strength %" "wait_for 'strength %'"
check "strength trace: 100 % line labelled" "grep -q '^[^│]*│ *100 ' '$tmp/screen' || grep -q '|    100 ' '$tmp/screen'"
T send-keys -t e2e t
check "keys: trace back to torque" "wait_for 'torque Nm'"
T resize-window -t e2e -x 140 -y 40
check "140 columns: load column D est" "wait_for 'D est'"
T resize-window -t e2e -x 120 -y 40
sleep 1 # the repaint at 120 columns before the next keys
check "120 columns: load column dropped" "wait_gone 'D est' && wait_for '6 wrist'"
# wrist fixed leaves two driven joints: the run cannot start, the last good
# result stays beside the error; undo makes it runnable again
T send-keys -t e2e BTab BTab 6 m
check "cannot run: error on the status line" "wait_for 'cannot run'"
check "cannot run: last good result kept" "grep -q 'last good result' '$tmp/screen' && grep -q '6 wrist' '$tmp/screen'"
T send-keys -t e2e u
check "undo: runs again" "wait_for 'undone' && wait_gone 'cannot run'"
check "undo: not modified" "wait_gone '\\[modified\\]'"

# --- a mouse click on a joint row of the limit table selects that joint
# (X10 mouse report: button 1 at column 41, row 6, 1-based, each plus 32)
T send-keys -t e2e -l "$(printf '\033[M I&')"
check "mouse: click selects joint 3" "wait_for 'joint hip 3/6'"

# --- quit without edits: no question
T send-keys -t e2e q
check "quit: exits without asking" "wait_shell"
check "quit: terminal sane" "tty_sane"

# --- quit with unsaved edits and y discards them
launch
wait_for 'Limits' >/dev/null
T send-keys -t e2e +
wait_for '\[modified\]' >/dev/null
T send-keys -t e2e q
check "quit y: asks" "wait_for 'unsaved edits'"
T send-keys -t e2e y
check "quit y: exits" "wait_shell"
check "quit y: file not touched" "grep -q '^radius = 0.08' '$scn'"
check "quit y: terminal sane" "tty_sane"

# --- SIGTERM restores the terminal
launch
wait_for 'Limits' >/dev/null
wait_until '[ -s "$tmp/pid" ]' 30 || :
kill -TERM "$(cat "$tmp/pid")" 2>/dev/null
check "SIGTERM: exits" "wait_shell"
check "SIGTERM: terminal sane" "tty_sane"

# --- SIGTERM with unsaved edits: they go to the recovery file, the
# scenario file is untouched, and the next start says how to restore them
launch
wait_for 'Limits' >/dev/null
T send-keys -t e2e : 'set trajectory.radius 0.11' Enter
wait_for 'radius  *0.11 m' >/dev/null
wait_until '[ -s "$tmp/pid" ]' 30 || :
kill -TERM "$(cat "$tmp/pid")" 2>/dev/null
check "SIGTERM unsaved: exits" "wait_shell"
check "SIGTERM unsaved: says where the edits went" "wait_for 'unsaved edits written to .*sts63-fixed.eva.recover'"
check "SIGTERM unsaved: recovery file holds the edit" "grep -q '^radius = 0.11' '$scn.recover'"
check "SIGTERM unsaved: scenario untouched" "! grep -q '^radius = 0.11' '$scn'"
check "SIGTERM unsaved: terminal sane" "tty_sane"
launch
check "next start: tells how to restore" "wait_for 'earlier session'"
check "next start: the notice is whole (wrapped in the pager)" "tr -d '\n ' <'$tmp/screen' | grep -q 'then:save.*sts63-fixed.eva'"
T send-keys -t e2e q
wait_for 'Limits' >/dev/null
T send-keys -t e2e : "load $scn.recover" Enter
check "restore: recovered radius loaded" "wait_for 'radius  *0.11 m'"
T send-keys -t e2e q
wait_shell >/dev/null
rm -f "$scn.recover"

# --- Ctrl-C (SIGINT) too, mid-animation
launch
wait_for 'Limits' >/dev/null
T send-keys -t e2e ' '
sleep 0.2
T send-keys -t e2e C-c
check "Ctrl-C: exits" "wait_shell"
check "Ctrl-C: terminal sane" "tty_sane"

# --- a signal inside a view opened over the main one (the help pager, the
# line editor) ends the explorer from there, terminal restored
launch
wait_for 'Limits' >/dev/null
T send-keys -t e2e '?'
wait_for 'evadyn explorer help' >/dev/null
wait_until '[ -s "$tmp/pid" ]' 30 || :
kill -TERM "$(cat "$tmp/pid")" 2>/dev/null
check "SIGTERM in the help: exits" "wait_shell"
check "SIGTERM in the help: terminal sane" "tty_sane"
launch
wait_for 'Limits' >/dev/null
T send-keys -t e2e : 'set trajectory.rad'
sleep 0.2
T send-keys -t e2e C-c
check "Ctrl-C in the line editor: exits" "wait_shell"
check "Ctrl-C in the line editor: terminal sane" "tty_sane"

# --- NO_COLOR (any value): attributes only, no colours
launch NO_COLOR=
wait_for 'Limits' >/dev/null
check "NO_COLOR: no colour codes" "! T capture-pane -p -e -t e2e | grep -q \"\$(printf '\\033')\\[\\([0-9]*;\\)*[34][0-7]m\""
T send-keys -t e2e q
check "NO_COLOR: quits" "wait_shell"

# --- a terminal that goes away without a SIGHUP reaching the explorer (its
# parent, like make, ignores the hang-up and waits): the explorer must see
# the dead terminal and exit, not poll it forever
T new-session -d -s hup -x 100 -y 30 -c "$tmp" \
    "sh -c 'trap \"\" HUP; echo \$\$ > $tmp/hup.sh; LANG=$lang \"$EVADYN\" \"$here/../presets/sts63-fixed.eva\"; :'"
hpid=
wait_until '[ -s "$tmp/hup.sh" ] && hpid=$(pgrep -P "$(cat "$tmp/hup.sh")" 2>/dev/null | head -n 1) && [ -n "$hpid" ]' 50 || :
sleep 0.5
T kill-session -t hup
check "terminal gone without SIGHUP: the explorer exits" \
    "[ -n \"\$hpid\" ] && wait_until '! kill -0 \$hpid 2>/dev/null' 50"
[ -n "$hpid" ] && kill -KILL "$hpid" 2>/dev/null

e2e_end e2e_explorer
