#!/bin/sh
# End-to-end: `evadyn run --report FILE.html` (SPEC §12) — one self-contained
# page a planner can attach to a review: valid HTML, every figure an SVG that
# parses and renders to a picture, no reference to anything outside the
# page, and a clear error naming the package when gnuplot is missing.
# Skips (exit 0) only when the checking tools are not installed.
. "$(dirname "$0")/lib_e2e.sh"
for tool in xmllint rsvg-convert gnuplot base64; do
    if ! command -v "$tool" >/dev/null 2>&1; then
        echo "SKIP e2e_report: $tool is not installed"
        exit 0
    fi
done

# Each <img src="data:image/svg+xml;base64,..."> of a page, decoded to
# $2/fig-N.svg; prints how many.
extract_svgs() {
    awk -v dir="$2" '
        /src="data:image\/svg\+xml;base64,$/ { n++; f = dir "/fig-" n ".b64"; on = 1; next }
        on && /"\/>$/ { sub(/"\/>$/, ""); print > f; close(f); on = 0; next }
        on { print > f }
        END { print n + 0 }' "$1"
    for b in "$2"/fig-*.b64; do
        [ -f "$b" ] && base64 -d "$b" >"${b%.b64}.svg"
    done
}

# --- a run that exceeds a limit (figures rendered in a TMPDIR of our own)
mkdir "$tmp/t"
TMPDIR="$tmp/t" "$EVADYN" run ../presets/sts63-fixed.eva --report "$tmp/fixed.html" >"$tmp/out" 2>"$tmp/err"
rc=$?
check "fixed: exit 0" "[ $rc -eq 0 ]"
check "fixed: nothing on stdout or stderr" "[ ! -s '$tmp/out' ] && [ ! -s '$tmp/err' ]"
check "fixed: valid HTML (xmllint --html)" \
    "xmllint --html --noout '$tmp/fixed.html' 2>'$tmp/lint' && [ ! -s '$tmp/lint' ]"
check "fixed: well-formed as XML too" "xmllint --noout '$tmp/fixed.html' 2>/dev/null"
check "fixed: names the scenario" "grep -q '<h1>evadyn report: STS-63 Spartan handling, fixed lower body</h1>' '$tmp/fixed.html'"
check "fixed: status exceeded" "grep -q 'Status: <span class=\"exceeded\">exceeded</span>' '$tmp/fixed.html'"
check "fixed: limit table with every joint" \
    "for j in ankle knee hip shoulder elbow wrist; do grep -q \"^\$j \" '$tmp/fixed.html' || exit 1; done"
check "fixed: the violations block" "grep -q '^limit violations:' '$tmp/fixed.html'"
check "fixed: the same table the terminal shows" \
    "\"$EVADYN\" run ../presets/sts63-fixed.eva | sed 's/&/\\&amp;/g; s/</\\&lt;/g; s/>/\\&gt;/g; s/\"/\\&quot;/g' >'$tmp/table' && grep -qF -f '$tmp/table' '$tmp/fixed.html'"
check "fixed: nothing loaded from outside the page" \
    "! grep -Eo '(src|href)=\"[^\"]{0,20}' '$tmp/fixed.html' | grep -vq 'src=\"data:image/svg'"
mkdir "$tmp/svg"
nsvg=$(extract_svgs "$tmp/fixed.html" "$tmp/svg")
check "fixed: three figures (joints, postures, % of strength)" "[ '$nsvg' -eq 3 ]"
for f in "$tmp"/svg/fig-*.svg; do
    n=$(basename "$f" .svg)
    check "fixed: $n parses as SVG" "xmllint --noout '$f' && grep -q '<svg' '$f'"
    check "fixed: $n renders to a non-blank PNG" \
        "rsvg-convert -f png -o '$tmp/$n.png' '$f' && [ \$(wc -c < '$tmp/$n.png') -gt 20000 ]"
done
check "fixed: no temporary directory left" "[ -z \"\$(ls -A '$tmp/t')\" ]"

# --- the same page from a scripted session, to stdout
printf 'load ../presets/sts63-fixed.eva\nreport -\n' | "$EVADYN" script - >"$tmp/script.html" 2>"$tmp/err"
check "script: report - writes the page to stdout" "head -n 1 '$tmp/script.html' | grep -q '^<!DOCTYPE html>'"
check "script: same page as run --report" "cmp -s '$tmp/script.html' '$tmp/fixed.html'"

# --- a failed run still gives a page that says so
"$EVADYN" run ../presets/sts63-fixed.eva --set trajectory.radius=0.16 --report "$tmp/fail.html" \
    >/dev/null 2>"$tmp/err"
rc=$?
check "failed run: exit 3" "[ $rc -eq 3 ]"
check "failed run: page says failed" "grep -q 'Status: <span class=\"failed\">failed</span>' '$tmp/fail.html'"
check "failed run: page valid" "xmllint --html --noout '$tmp/fail.html' 2>'$tmp/lint' && [ ! -s '$tmp/lint' ]"

# --- names that need escaping stay text
printf '[scenario]\nname = <b>A & B</b> "quoted"\n' >"$tmp/name.eva"
sed -n '/^\[model\]/,$p' ../presets/sts63-fixed.eva | sed 's|file = astronaut.sd|file = '"$(cd .. && pwd)"'/presets/astronaut.sd|' >>"$tmp/name.eva"
"$EVADYN" run "$tmp/name.eva" --report "$tmp/name.html" >/dev/null 2>"$tmp/err"
check "escaping: page valid with markup in the name" \
    "xmllint --html --noout '$tmp/name.html' 2>'$tmp/lint' && [ ! -s '$tmp/lint' ]"
check "escaping: the name is text" "grep -q '&lt;b&gt;A &amp; B&lt;/b&gt; &quot;quoted&quot;' '$tmp/name.html'"

# --- without gnuplot: a clear error naming the package, nothing written
EVADYN_GNUPLOT="$tmp/no-such-gnuplot" "$EVADYN" run ../presets/sts63-fixed.eva \
    --report "$tmp/none.html" >/dev/null 2>"$tmp/err"
rc=$?
check "no gnuplot: exit 2" "[ $rc -eq 2 ]"
check "no gnuplot: names the package" "grep -q 'gnuplot-nox' '$tmp/err'"
check "no gnuplot: nothing half-written" "[ ! -e '$tmp/none.html' ] && ! ls -a '$tmp' | grep -q '^\.none'"

e2e_end e2e_report
