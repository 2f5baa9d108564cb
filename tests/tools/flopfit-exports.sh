#!/bin/sh
# flopfit on instrument-export-shaped tables (tests/data/exports): each is
# read and written as materials; the same paints in long, wide, ';' and
# L*C*h forms give the same fits; a headerless L*C*h table is refused
# unless its columns are named.  Run with flopfit on PATH and TOP = the
# repository root.
set -u
ex="$TOP/tests/data/exports"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failures=0

fail() {
	echo "FAIL: $*"
	failures=$((failures + 1))
}

# ok NAME FLOPFIT-ARGS...: exit 0, a .rad with materials
ok() {
	name=$1; shift
	rm -f "$tmp/$name.rad"
	flopfit -o "$tmp/$name.rad" "$@" >"$tmp/$name.out" 2>"$tmp/$name.err" ||
		fail "$name: exit $?: $(cat "$tmp/$name.err")"
	grep -q '^void BRTDfunc ' "$tmp/$name.rad" 2>/dev/null ||
		fail "$name: no material written"
}

# ---- each layout: exit 0 and a material file --------------------------------
ok mat12 "$ex/ma-t12-long.csv"
[ "$(grep -c '^void BRTDfunc' "$tmp/mat12.rad")" -eq 6 ] ||
	fail "MA-T12: 3 panels x 2 illuminations"
grep -q '^void BRTDfunc gold-metallic-paint_@15$' "$tmp/mat12.rad" ||
	fail "MA-T12: the 15 degree material's name"
grep -q '^void BRTDfunc gold-metallic-paint_@45$' "$tmp/mat12.rad" ||
	fail "MA-T12: the 45 degree material's name"
grep -q "ma-t12-long.csv:1: CIELAB white d65/10, from the column headers" \
	"$tmp/mat12.err" || fail "MA-T12: the white is not reported"
grep -q "d65/10 white" "$tmp/mat12.rad" || fail "MA-T12: the material's white"
grep -q "ignored 3 columns of display RGB values: 'r', 'g', 'b'" "$tmp/mat12.err" ||
	fail "MA-T12: r,g,b note"
grep -q "ignored 1 column of dates and times: 'Date/Time'" "$tmp/mat12.err" ||
	fail "MA-T12: Date/Time note"
grep -q "12 readings at negative aspecular angles (-45, -30, -15) kept" \
	"$tmp/mat12.err" || fail "MA-T12: negative angles note"
ok pre "$ex/ma-t12-preamble.csv"
grep -q "ma-t12-preamble.csv:1: skipped 3 lines before the header" \
	"$tmp/pre.err" || fail "preamble note"
ok byk "$ex/byk-wide.csv"
[ "$(grep -c '^void BRTDfunc' "$tmp/byk.rad")" -eq 3 ] || fail "BYK: 3 panels"
grep -q "ignored 7 columns of sparkle and graininess" "$tmp/byk.err" ||
	fail "BYK: sparkle note"
ok semi "$ex/lab-semicolon.csv"
[ "$(grep -c '^void BRTDfunc' "$tmp/semi.rad")" -eq 3 ] || fail "';': 3 panels"
ok lch "$ex/lch.csv"
ok names "$ex/names.csv"
grep -q "^# flopfit: sample 'Panel \"A\" #1, lot 7' (.*names.csv:2)" "$tmp/names.rad" &&
	grep -q '^void BRTDfunc Panel__A__#1,_lot_7$' "$tmp/names.rad" ||
	fail "names: the quoted panel"

# ---- the same paints in every form: the same fits (D65/10 white) ------------
fits() {  # file, options: TSV without the file column, " @45" dropped
	f=$1; shift
	flopfit -white d65/10 "$@" "$f" 2>/dev/null | cut -f 1,3- | sed 's/ @45	/	/'
}
fits "$ex/ma-t12-long.csv" -illum 45 >"$tmp/f.long"
fits "$ex/ma-t12-preamble.csv" -illum 45 >"$tmp/f.pre"
fits "$ex/byk-wide.csv" >"$tmp/f.wide"
fits "$ex/lab-semicolon.csv" >"$tmp/f.semi"
[ "$(wc -l <"$tmp/f.long")" -eq 7 ] || fail "-illum 45: 3 panels x 2 fits + header"
cmp -s "$tmp/f.long" "$tmp/f.pre" || fail "preamble form differs"
cmp -s "$tmp/f.long" "$tmp/f.wide" || fail "wide BYK form differs from the long one"
cmp -s "$tmp/f.long" "$tmp/f.semi" || fail "';' decimal-comma form differs"
# -illum takes lists and repeats; 15 alone gives the 15 degree halves
[ "$(flopfit -illum 15 -interp pchip "$ex/ma-t12-long.csv" 2>/dev/null |
	awk -F '\t' 'NR > 1 { print $3 }' | sort -u)" = 15 ] || fail "-illum 15"
[ "$(flopfit -illum 15,45 -interp pchip "$ex/ma-t12-long.csv" 2>/dev/null | wc -l)" -eq 7 ] ||
	fail "-illum 15,45"
[ "$(flopfit -illum 15 -illum 45 -interp pchip "$ex/ma-t12-long.csv" 2>/dev/null |
	wc -l)" -eq 7 ] || fail "-illum repeated"
# -s matches the panel name as well as 'panel @illum'
[ "$(flopfit -select gold-metallic-paint -interp pchip "$ex/ma-t12-long.csv" 2>/dev/null |
	wc -l)" -eq 3 ] || fail "-s panel name"
[ "$(flopfit -select 'gold-metallic-paint @15' -interp pchip "$ex/ma-t12-long.csv" \
	2>/dev/null | wc -l)" -eq 2 ] || fail "-s 'panel @15'"

# ---- L*C*h: with a header, and without one only when named -------------------
flopfit "$ex/lch-noheader.csv" >"$tmp/out" 2>"$tmp/err"
[ $? -eq 1 ] || fail "headerless L*C*h accepted"
[ -s "$tmp/out" ] && fail "headerless L*C*h: output"
grep -q "lch-noheader.csv:1: readings without a header line.*L\*a\*b\* and L\*C\*h readings look alike (-columns names them)" \
	"$tmp/err" || fail "headerless message: $(cat "$tmp/err")"
flopfit -columns sample,geometry,L,C,h "$ex/lch-noheader.csv" 2>/dev/null |
	cut -f 1,3- >"$tmp/named" || fail "-columns"
flopfit "$ex/lch.csv" 2>/dev/null | cut -f 1,3- >"$tmp/headed"
cmp -s "$tmp/named" "$tmp/headed" || fail "-columns differs from the header"
ok lchnamed -columns sample,geometry,L,C,h "$ex/lch-noheader.csv"
flopfit -columns sample,geometry,L,a,b "$ex/lch.csv" >/dev/null 2>"$tmp/err"
[ $? -eq 1 ] && grep -q "has a header line" "$tmp/err" ||
	fail "-columns on a table with a header: $(cat "$tmp/err")"

# ---- whites --------------------------------------------------------------------
flopfit -white d50/2 "$ex/ma-t12-long.csv" >/dev/null 2>"$tmp/err" || fail "-w d50/2"
grep -q "ma-t12-long.csv:1: warning: the column headers are for white d65/10, -white says d50/2" \
	"$tmp/err" || fail "-w contradiction warning: $(cat "$tmp/err")"
flopfit -white d65/10 "$ex/ma-t12-long.csv" >/dev/null 2>"$tmp/err"
grep -q "warning" "$tmp/err" && fail "-w agreeing with the file warned"
printf 'Name,Geometry,L* (A/10),a* (A/10),b* (A/10)\np,45as15,1,2,3\np,45as45,1,2,3\np,45as110,1,2,3\n' \
	>"$tmp/a10.csv"
flopfit "$tmp/a10.csv" >"$tmp/out" 2>"$tmp/err"
[ $? -eq 1 ] && grep -q "a10.csv:1: the column headers' white a/10 is not known" \
	"$tmp/err" || fail "unknown white: $(cat "$tmp/err")"
flopfit -white d65/10 "$tmp/a10.csv" >/dev/null 2>&1 || fail "unknown white with -w"

printf 'Name,Geometry,L* (D65),a* (D65),b* (D65)\np,45as15,60,2,3\np,45as45,40,2,3\np,45as110,30,2,3\n' \
	>"$tmp/d65.csv"
flopfit -o "$tmp/d65.rad" "$tmp/d65.csv" >/dev/null 2>"$tmp/err" || fail "(D65): $(cat "$tmp/err")"
grep -q "d65.csv:1: CIELAB white d65/2: the column headers name d65 and no observer, taken as 2 degrees" \
	"$tmp/err" || fail "(D65) without observer not said: $(cat "$tmp/err")"
grep -q "d65/2 white" "$tmp/d65.rad" || fail "(D65): the material's white"
flopfit -white d65/2 "$tmp/d65.csv" >/dev/null 2>"$tmp/err"
grep -q "warning" "$tmp/err" && fail "-white d65/2 agreeing with (D65) warned"

# ---- materials of a panel at two illuminations -------------------------------
rm -f "$tmp/one.rad"
flopfit -select gold-metallic-paint -M gold -o "$tmp/one.rad" "$ex/ma-t12-long.csv" \
	>/dev/null 2>"$tmp/err"
[ $? -eq 1 ] && grep -q -- "-M: 2 samples, one material name (choose one with -select or -illum)" \
	"$tmp/err" || fail "-M with two illuminations: $(cat "$tmp/err")"
[ -e "$tmp/one.rad" ] && fail "-M with two illuminations wrote a file"
ok gold -select gold-metallic-paint -illum 45 -M gold "$ex/ma-t12-long.csv"
grep -q '^void BRTDfunc gold$' "$tmp/gold.rad" || fail "-illum 45 -M gold"

# ---- refusals: located, exit 1, no output ------------------------------------
bad() {  # name, expected message, content (printf format)
	name=$1 msg=$2; shift 2
	printf "$@" >"$tmp/$name"
	(cd "$tmp" && flopfit "$name" >"$tmp/out" 2>"$tmp/err")
	rc=$?
	[ $rc -eq 1 ] || fail "$name: exit $rc, expected 1"
	[ -s "$tmp/out" ] && fail "$name: output on stdout"
	grep -qF -- "flopfit: $name:$msg" "$tmp/err" ||
		fail "$name: message '$(cat "$tmp/err")', expected '$name:$msg'"
}
bad spectral.csv "1: only spectral columns (4): spectral data is not read; export L*a*b*" \
	'Name,Geometry,400,410,420,430\np,45as15,1,2,3,4\n'
bad badcol.csv "1: column 'L*15 45as15': cannot interpret it (more than one geometry)" \
	'Name,L*15 45as15,a*15,b*15\n'
bad twowhites.csv "1: column 'a* (D50/2)' is for white d50/2, column 'L* (D65/10)' for d65/10" \
	'Name,Geometry,L* (D65/10),a* (D50/2),b*\n'
bad ambiguous.csv "2: geometry without an illumination angle, and the table has readings at 15 degree illumination" \
	'Name,Geometry,L,a,b\np,as15,1,2,3\np,as45,1,2,3\np,as110,1,2,3\np,15as15,1,2,3\np,15as45,1,2,3\np,15as80,1,2,3\n'
bad az.csv "2: out-of-plane geometry '45as25az90' is not supported" \
	'Name,Geometry,L,a,b\np,45as25az90,1,2,3\n'

[ $failures -eq 0 ] || { echo "$failures failure(s)"; exit 1; }
echo "flopfit-exports: all checks passed"
