#!/bin/sh
# End-to-end: the explorer's segment list on presets/move-15cm-forward.eva
# driven in a headless tmux (SPEC §9, issue 12): open it with p, add a
# segment, edit its duration (and mark it as a sweep key), move it, delete
# one, undo and redo, and the screen says so each time; the trace ticks the
# joins; :save writes the segments renumbered 1..N without a gap (comments
# with their segments, the new one the clean way), and the file runs. Then
# the shape row turns a circle scenario into a path (the circle as one arc)
# in one undo step, and the list fits its pane at 80x24 and 120x36. Skips
# (exit 0) only when tmux is not installed.
. "$(dirname "$0")/lib_e2e.sh"
. "$here/lib_tmux.sh"

cp "$here/../presets/move-15cm-forward.eva" "$here/../presets/sts63-fixed.eva" \
    "$here/../presets/astronaut.sd" "$tmp/"
scn=$tmp/move-15cm-forward.eva

# the list pane: the left 28 columns of the screen
pane() { cut -c1-28 "$tmp/screen"; }
# the list stays in its 28 columns: on every line between the header and
# the status line the pane's divider follows column 28 (the list is ASCII)
fits() {
    d='|'
    [ "$lang" = C.UTF-8 ] && d='│'
    n=$(sed -n "2,$(($1 - 1))p" "$tmp/screen" | cut -c29-$((28 + ${#d})) | grep -cv "^$d\$")
    [ "$n" -eq 0 ]
}

if ! T -f /dev/null new-session -d -s e2e -x 80 -y 24 -c "$tmp" \
    "env LANG=$lang LC_ALL= TERM=screen PS1='e2e\$ ' sh"; then
    echo "FAIL tmux cannot start a server"
    exit 1
fi
T set-option -g -t e2e status off >/dev/null 2>&1
T send-keys -t e2e "cd $tmp && \"$EVADYN\" \"$scn\"" Enter

# --- the path scenario opens on its segments row; p lists the two segments
check "opens: segments row" "wait_for 'segments  *2 (p)'"
T send-keys -t e2e p
check "list: title counts segments and time" "wait_for 'Path  2 segments, 25 s'"
check "list: segment 1 is the line" "wait_for '^ 1 line 0.15 0 m  *20s'"
check "list: segment 2 is the hold" "wait_for '^ 2 hold  *5s'"
check "list: keys of segment 1 below" "pane | grep -q '^segment.1  0-20 s' && pane | grep -q '^ to  *0.15 0 m'"
check "list: footer from the key table" "grep -q 'a add  d del' '$tmp/screen'"
check "list: 80x24 fits its pane" "fits 24"
if [ "$lang" = C.UTF-8 ]; then
    check "trace: a tick at the join (20 s)" "grep -q '┴' '$tmp/screen'"
fi

# --- a adds a line of 1 s after segment 1: segment.2, the hold becomes 3
T send-keys -t e2e a
check "add: three segments, 26 s" "wait_for 'Path  3 segments, 26 s'"
check "add: new segment.2 at the defaults" "wait_for '^ 2 line 0 0 m  *1s'"
check "add: the hold renumbered to 3" "wait_for '^ 3 hold  *5s'"
check "add: status says so" "grep -q 'added segment.2' '$tmp/screen'"

# --- its duration: Enter (to its keys), down to duration, Enter, type 3
T send-keys -t e2e Enter
wait_for '^ kind  *line' >/dev/null
T send-keys -t e2e j j j
sleep 0.2
T send-keys -t e2e Enter
sleep 0.2
T send-keys -t e2e C-u 3 Enter
check "edit: duration 3 s" "wait_for 'Path  3 segments, 28 s'"
check "edit: the list shows it" "wait_for '^ 2 line 0 0 m  *3s'"
check "edit: status names the key" "grep -q 'segment.2.duration = 3' '$tmp/screen'"

# --- v marks the key as a sweep key (its number in the margin), v again unmarks
T send-keys -t e2e v
check "sweep key: marked" "wait_for 'sweep: segment.2.duration' && pane | grep -q '^1duration  *3 s'"
T send-keys -t e2e v
check "sweep key: unmarked" "wait_for 'no sweep keys marked' && pane | grep -q '^ duration  *3 s'"

# --- J moves it below the hold
T send-keys -t e2e J
check "move: status" "wait_for 'segment.2 is now segment.3'"
check "move: hold is segment 2" "wait_for '^ 2 hold  *5s'"
check "move: the line is segment 3" "wait_for '^ 3 line 0 0 m  *3s'"

# --- select the hold (up from the keys to the segment rows) and delete it
T send-keys -t e2e k k k k k
sleep 0.3
T send-keys -t e2e d
check "delete: two segments, 23 s" "wait_for 'Path  2 segments, 23 s'"
check "delete: status names it" "grep -q 'deleted segment.2 (hold, 5 s)' '$tmp/screen'"
check "delete: the rest renumbered" "pane | grep -q '^ 2 line 0 0 m  *3s' && ! pane | grep -q '^ 3 '"

# --- undo brings the hold back, redo deletes it again
T send-keys -t e2e u
check "undo: the hold is back" "wait_for 'Path  3 segments, 28 s' && pane | grep -q '^ 2 hold'"
T send-keys -t e2e U
check "redo: deleted again" "wait_for 'Path  2 segments, 23 s'"

# --- the list fits a larger terminal too
T resize-window -t e2e -x 120 -y 36
check "120x36: list redrawn in its pane" "wait_for 'Path  2 segments, 23 s' && fits 36"
check "120x36: limit table beside it" "grep -q 'Path  2 segments.*Limits' '$tmp/screen'"
T resize-window -t e2e -x 80 -y 24

# --- back to the parameters, save with :save
T send-keys -t e2e q
check "close: parameters again" "wait_for 'segments  *2 (p)'"
T send-keys -t e2e : save Enter
check "save: status" "wait_for 'saved to'"
f=$scn
check "save: segment.1 kept with its comment" "grep -q '^to = 0.15 0  *# m, anterior' '$f'"
check "save: segment.2 the 3 s line" "awk '/^\[segment.2\]/{s=1;next} /^\[/{s=0} s' '$f' | grep -q '^duration = 3' && awk '/^\[segment.2\]/{s=1;next} /^\[/{s=0} s' '$f' | grep -q '^kind = line'"
check "save: no segment.3" "! grep -q 'segment.3' '$f'"
check "save: the deleted hold's comment gone with it" "! grep -q 'the legs settle' '$f'"
check "save: the added segment written the clean way" "awk '/^\[segment.2\]/{s=1;next} /^\[/{s=0} s' '$f' | grep -q '^kind = line  *# line | rotate | hold | arc'"
"$EVADYN" run "$f" >"$tmp/run.out" 2>"$tmp/run.err"
rc=$?
check "save: the file runs (exit $rc)" "[ $rc -eq 0 ] || [ $rc -eq 1 ]"
check "save: two segments, 23 s in its inputs" "grep -q '2 segments, 23 s' '$tmp/run.out'"
T send-keys -t e2e q
check "quit: no question after the save" "wait_shell"

# --- the shape row: a circle scenario to path is the circle as an arc,
# and one undo step back
T send-keys -t e2e "\"$EVADYN\" \"$tmp/sts63-fixed.eva\"" Enter
wait_for 'radius  *0.15 m' >/dev/null
T send-keys -t e2e k +
check "shape: path" "wait_for 'shape  *path'"
check "shape: the circle as an arc" "grep -q 'shape = path: segment.1 is the' '$tmp/screen'"
check "shape: one segment row" "grep -q 'segments  *1 (p)' '$tmp/screen'"
T send-keys -t e2e p
check "shape: listed as an arc" "wait_for '^ 1 arc r0.15'"
T send-keys -t e2e q u
check "shape: undone to circle" "wait_for 'segments  *0 (p)' && wait_for 'shape  *circle'"
T send-keys -t e2e : 'q!' Enter
check "quit" "wait_shell"

e2e_end e2e_explorer_path
