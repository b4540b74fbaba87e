#!/bin/sh
# End-to-end: the tree ships no stray files. Every tracked file matches one
# of the expected patterns below (sources, tests, docs, presets, corpora),
# and none is an editor, build or session leftover (a committed
# presets/*.eva.recover made every fresh clone offer to restore it over the
# preset). Outside a git checkout (a release tarball) there is nothing to
# check.
. "$(dirname "$0")/lib_e2e.sh"
top=$(cd "$here/.." && pwd)
if ! command -v git >/dev/null 2>&1 || ! git -C "$top" rev-parse --is-inside-work-tree >/dev/null 2>&1; then
    echo "SKIP not a git checkout"
    exit 0
fi
list=$tmp/files
git -C "$top" ls-files >"$list"

expected() {
    case $1 in
    # leftovers, wherever they are
    *.recover | *.orig | *.rej | *~ | *.swp | */.\#* | .\#* | *.o | *.a | *.d | *.log | */core | core | \
        core.* | */core.* | *.png | *.svg | *.pdf) return 1 ;;
    .ci/* | .gitignore | HACKING.md | Makefile | README.md | LICENSE* | man/*.1) return 0 ;;
    src/*.c | src/*.h | bench/*.c | bench/*.h) return 0 ;;
    tests/*.c | tests/*.h | tests/*.sh | tests/fuzz-regress/README | tests/fuzz-regress/*/* | tests/data/*) return 0 ;;
    fuzz/*.c | fuzz/*.h | fuzz/*.dict | fuzz/corpus/*/*) return 0 ;;
    presets/*.eva | presets/*.sd) return 0 ;;
    contrib/*/*) return 0 ;;
    esac
    return 1
}

stray=""
while IFS= read -r f; do
    expected "$f" || stray="$stray $f"
done <"$list"
if [ -z "$stray" ]; then ok "every tracked file is an expected one ($(wc -l <"$list") files)"; else bad "stray files in the tree:$stray"; fi
if git -C "$top" check-ignore -q presets/x.eva.recover; then ok "*.recover is ignored"; else bad "*.recover is not in .gitignore"; fi
if git -C "$top" check-ignore -q build/x.o && git -C "$top" check-ignore -q evadyn; then ok "build output is ignored"; else bad "build output is not ignored"; fi
# the patterns themselves catch what they are meant to
for f in presets/sts63-fixed.eva.recover src/x.c.orig tests/core presets/a.eva~; do
    if expected "$f"; then bad "pattern list accepts $f"; else ok "pattern list refuses $f"; fi
done
e2e_end e2e_tree
