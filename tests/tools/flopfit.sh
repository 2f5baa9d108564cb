#!/bin/sh
# flopfit: real output on the shipped paint data and on synthetic curves,
# layouts that must agree, and bad input (file:line message, exit 1, no
# output).  Run with flopfit on PATH and TOP = the repository root.
. "$TOP/tests/tools/lib.sh"
paints="$TOP/tests/data/paints/derived_multiangle_lab.csv"

# field of the TSV row whose columns 1 and 4 are SAMPLE and FIT, by header name
col() {  # file sample fit name
	awk -F '\t' -v s="$2" -v f="$3" -v n="$4" '
		NR == 1 { for (i = 1; i <= NF; i++) if ($i == n) c = i; next }
		$1 == s && $4 == f { print $c }' "$1"
}

# ---- the paint data: hold-out means of standards.md section 5 -------------
# (fitted at 15/45/110, over the 16 effect paints; the plain polynomials,
# -c none)
flopfit -summary -c none -angles 15,45,110 -interp quad,lngamma -exclude white-paint "$paints" \
	>"$tmp/m.tsv" || fail "flopfit -m"
mean() {  # fit angle
	awk -F '\t' -v f="$1" -v a="$2" '$1 == f && $2 == a { print $7 }' "$tmp/m.tsv"
}
near "$(mean quad 25)" 5.7 0.05 "quad dE*ab at 25"
near "$(mean quad 75)" 10.2 0.05 "quad dE*ab at 75"
near "$(mean lngamma 25)" 1.8 0.05 "lngamma dE*ab at 25"
near "$(mean lngamma 75)" 1.1 0.05 "lngamma dE*ab at 75"
n=$(awk -F '\t' '$1 == "quad" && $2 == 25 { print $3 }' "$tmp/m.tsv")
[ "$n" = 16 ] || fail "-x white-paint left $n samples"
[ "$(awk -F '\t' '$1 == "lngamma" && $2 == "all" { print $3 }' "$tmp/m.tsv")" = 32 ] ||
	fail "-m pools 16 paints x 2 angles"
# the defaults: pchip and the paper's quadratic at every positive angle,
# scored by leaving one out; the figures of tests/data/paints/README.md
flopfit -summary "$paints" >"$tmp/md.tsv" || fail "flopfit -summary (defaults)"
[ "$(head -n 1 "$tmp/md.tsv")" = "$(printf 'fit\tangle\tn\tdE00_mean\tdE00_p95\tdE00_max\tdE76_mean\tdE76_p95\tdE76_max')" ] ||
	fail "-m header"
near "$(awk -F '\t' '$1 == "pchip" && $2 == "all" { print $4 }' "$tmp/md.tsv")" \
	1.0503 1e-4 "default pchip mean dE00"
near "$(awk -F '\t' '$1 == "quad" && $2 == "all" { print $4 }' "$tmp/md.tsv")" \
	5.4139 1e-4 "default quad mean dE00"
[ "$(awk -F '\t' '$1 == "pchip" && $2 == "all" { print $3 }' "$tmp/md.tsv")" = 51 ] ||
	fail "leave one out: 17 paints x 25, 45, 75"

# ---- the full table ----------------------------------------------------------
flopfit "$paints" >"$tmp/all.tsv" 2>"$tmp/err" || fail "flopfit on the paints"
# stderr: one note, on the -15 readings the fits leave out
[ "$(cat "$tmp/err")" = "flopfit: $paints:2: 17 readings at negative aspecular angles (-15) kept for tables, not fitted: the BRDF sees only the unsigned aspect angle" ] ||
	fail "unexpected stderr: $(cat "$tmp/err")"
[ "$(head -n 1 "$tmp/all.tsv" | cut -f 1,4)" = "$(printf 'sample\tfit')" ] ||
	fail "header line"
[ "$(wc -l <"$tmp/all.tsv")" -eq 35 ] || fail "17 paints x 2 fits + header"
[ "$(awk -F '\t' 'NR > 1 { print $4 }' "$tmp/all.tsv" | sort -u | tr '\n' ' ')" = \
	"pchip quad " ] || fail "default fits: pchip and quad"
# all rows have as many fields as the header
awk -F '\t' 'NR == 1 { n = NF } NF != n { exit 1 }' "$tmp/all.tsv" ||
	fail "ragged table"
# flop index of silver-metallic-paint by hand (bc -l):
# 2.69 * e(1.11*l(108.56-8.72)) / e(0.86*l(40.91)) = 18.31500
near "$(col "$tmp/all.tsv" silver-metallic-paint quad flop_index)" 18.3150 1e-4 \
	"silver flop index"
[ "$(col "$tmp/all.tsv" silver-metallic-paint quad fi_from)" = measured ] ||
	fail "flop index from the readings"
# -15 is read but not scored: leave one out holds out 25, 45 and 75
[ "$(col "$tmp/all.tsv" pearl-paint pchip holdouts)" = 3 ] || fail "hold-out count"
[ "$(col "$tmp/all.tsv" pearl-paint pchip holdout_by)" = loo ] || fail "holdout_by"
grep -q 'dE00@-15' "$tmp/all.tsv" && fail "-15 scored as a hold-out"
# the paper's fit at 15/45/110 scores the rest, 25 and 75
flopfit -angles 15,45,110 -interp quad,lngamma "$paints" >"$tmp/q3.tsv" || fail "-a 15,45,110"
[ "$(col "$tmp/q3.tsv" pearl-paint lngamma holdouts)" = 2 ] || fail "-a hold-out count"
[ "$(col "$tmp/q3.tsv" pearl-paint lngamma holdout_by)" = rest ] || fail "-a holdout_by"
# the fit passes through its angles: c0 + c1 g + c2 g^2 at 45 = L*45 = 40.91
l45=$(awk -F '\t' '$1 == "silver-metallic-paint" && $4 == "quad" {
	printf "%.6f", $6 + 45 * $7 + 45 * 45 * $8 }' "$tmp/q3.tsv")
near "$l45" 40.91 1e-6 "quad through L*45"
l110=$(awk -F '\t' '$1 == "silver-metallic-paint" && $4 == "lngamma" {
	u = log(110); printf "%.6f", $6 + u * $7 + u * u * $8 }' "$tmp/q3.tsv")
near "$l110" 8.72 1e-6 "lngamma through L*110"

# ---- a synthetic paint: L* = 100 - 2 g + 0.0125 g^2 (minimum at 80) --------
echo sample,illum,aspecular,L,a,b >"$tmp/syn.csv"
for g in 15 25 45 75 110; do
	awk -v g=$g 'BEGIN { printf "syn,45,%g,%.10g,%.10g,%.10g\n", g,
		100 - 2 * g + 0.0125 * g * g, 0.1 * g, -0.05 * g }'
done >>"$tmp/syn.csv"
flopfit -interp quad -angles all "$tmp/syn.csv" >"$tmp/syn.tsv" || fail "synthetic fit"
near "$(col "$tmp/syn.tsv" syn quad L_c0)" 100 1e-8 "synthetic c0"
near "$(col "$tmp/syn.tsv" syn quad L_c1)" -2 1e-9 "synthetic c1"
near "$(col "$tmp/syn.tsv" syn quad L_c2)" 0.0125 1e-11 "synthetic c2"
near "$(col "$tmp/syn.tsv" syn quad L_hold)" 80 1e-6 "hold at -c1/(2 c2)"
[ "$(col "$tmp/syn.tsv" syn quad a_hold)" = - ] || fail "a* is not held"
[ "$(col "$tmp/syn.tsv" syn quad holdouts)" = 3 ] || fail "-a all: leave one out"
# the data are one quadratic: any four of them give it back
near "$(col "$tmp/syn.tsv" syn quad dE76_mean)" 0 1e-6 "quadratic data, quadratic fit"
# flop index from the fit (no reading at 110 here? there is: measured)
[ "$(col "$tmp/syn.tsv" syn quad fi_from)" = measured ] || fail "synthetic fi_from"
# a perfect diffuser: in gamut, peak 1
printf 'sample aspecular L a b\nw 15 100 0 0\nw 45 100 0 0\nw 110 100 0 0\n' \
	>"$tmp/white.txt"
flopfit -interp lngamma "$tmp/white.txt" >"$tmp/white.tsv" || fail "white diffuser"
near "$(col "$tmp/white.tsv" w lngamma cmax)" 1 1e-6 "white C_max"
near "$(col "$tmp/white.tsv" w lngamma flop_index)" 0 0 "white flop index"
# three positive angles: two left, too few for a quadratic to hold one out
[ "$(col "$tmp/white.tsv" w lngamma holdouts)" = 0 ] || fail "no hold-out left"
[ "$(col "$tmp/white.tsv" w lngamma dE00_mean)" = - ] || fail "no mean without hold-outs"
# out of the sRGB gamut: clamped everywhere
printf 'sample aspecular L a b\ng 15 60 -100 60\ng 45 60 -100 60\ng 110 60 -100 60\n' \
	>"$tmp/green.txt"
flopfit -interp quad "$tmp/green.txt" >"$tmp/green.tsv" || fail "green"
near "$(col "$tmp/green.tsv" g quad clamped)" 1 0 "green clamped fraction"
awk -v m="$(col "$tmp/green.tsv" g quad rgb_min)" 'BEGIN { exit !(m < 0) }' ||
	fail "green rgb_min < 0"

# ---- energy: the albedo flopfit reports is at most 1 for every coat form ----
printf 'sample,illum,aspecular,L,a,b\nw,45,15,100,0,0\nw,45,25,100,0,0\nw,45,45,100,0,0\nw,45,75,100,0,0\nw,45,110,100,0,0\n' \
	>"$tmp/w100.csv"
for coat in "" "-C mirror" "-r 0.05" "-g20 60" "-g60 60" "-g85 60"; do
	for t in sum through bare; do
		# shellcheck disable=SC2086
		flopfit -interp pchip $coat -base $t "$paints" "$tmp/w100.csv" >"$tmp/en.tsv" ||
			fail "energy $coat -t $t"
		awk -F '\t' 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "albedo_max") c = i; next }
			{ n++; if (!($c > 0 && $c <= 1)) bad++ } END { exit !(n == 18 && !bad) }' \
			"$tmp/en.tsv" || fail "albedo above 1 with $coat -t $t"
	done
done
# the L* = 100 white under a mirror coat seen through it reflects more than
# it receives unless scaled; the material says so, and so does stderr
flopfit -C mirror -o "$tmp/w.rad" "$tmp/w100.csv" 2>"$tmp/w.err" || fail "-o white"
grep -q '^# albedo at most 0.9990 .*base scaled by 0.97' "$tmp/w.rad" ||
	fail "scaled white comment: $(grep albedo "$tmp/w.rad")"
grep -q "note: sample 'w'.*the base is scaled by" "$tmp/w.err" || fail "scaled white note"
flopfit -H -C mirror "$tmp/w100.csv" | grep -q 'albedo at most 0.9990 at 89 degree incidence; the base is scaled' ||
	fail "-H albedo line"

# ---- layouts agree: wide and long, stdin, labels ------------------------------
head -n 8 "$paints" >"$tmp/long.csv"      # comment, header, silver's 6 rows
awk -F , 'NR == 2 { print "sample geometry L* a* b*" }
	NR > 2 { printf "%s %s %s %s %s\n", $1, "45as" $3, $4, $5, $6 }' \
	"$tmp/long.csv" >"$tmp/label.txt"
awk -F , 'NR > 2 { h = h "," "L_45as" $3 ",a_45as" $3 ",b_45as" $3;
	v = v "," $4 "," $5 "," $6 } END { print "sample" h; print $1 v }' \
	"$tmp/long.csv" >"$tmp/wide.csv"
flopfit "$tmp/long.csv" | cut -f 1,3- >"$tmp/o1"
flopfit <"$tmp/label.txt" | cut -f 1,3- >"$tmp/o2"
flopfit "$tmp/wide.csv" | cut -f 1,3- >"$tmp/o3"
cmp -s "$tmp/o1" "$tmp/o2" || fail "label layout differs from the long one"
cmp -s "$tmp/o1" "$tmp/o3" || fail "wide layout differs from the long one"
[ "$(flopfit <"$tmp/label.txt" | awk -F '\t' 'NR == 2 { print $2 }')" = "standard input" ] ||
	fail "stdin name"
# sample filter
[ "$(flopfit -select 'gold*' -interp quad "$paints" | wc -l)" -eq 4 ] || fail "-s gold*"
# human-readable output names the sample and the hold-out errors
flopfit -H -select pearl-paint "$paints" >"$tmp/h.txt" || fail "-H"
grep -q '^pearl-paint (' "$tmp/h.txt" || fail "-H sample line"
grep -q 'hold-out dE00 (leave one out): 25: ' "$tmp/h.txt" || fail "-H hold-out line"
# out-of-plane columns: refused, or skipped with -z and a warning
printf 's,geom,L,a,b\nx,45as15,1,2,3\nx,45as25az90,4,5,6\nx,45as45,7,8,9\nx,45as110,10,11,12\n' \
	>"$tmp/az.csv"
flopfit -z "$tmp/az.csv" >"$tmp/az.tsv" 2>"$tmp/az.err" || fail "-z"
grep -q "az.csv:3: warning: skipped 1 out-of-plane geometry ('45as25az90' first)" \
	"$tmp/az.err" || fail "-z warning: $(cat "$tmp/az.err")"
# 15 degree illumination is fitted the same way
printf 'sample geometry L a b\nr 15as-45 40 30 20\nr 15as15 41 31 21\nr 15as45 42 32 22\nr 15as80 43 33 23\n' \
	>"$tmp/i15.txt"
[ "$(flopfit -interp quad -angles 15,45,80 "$tmp/i15.txt" | awk -F '\t' 'NR == 2 { print $3 }')" \
	= 15 ] || fail "15 degree illumination"
# usage and defaults
flopfit -h | grep -q '^usage: flopfit' || fail "-h"
help_lists flopfit -interp -angles -c -white -primaries -norm -select -exclude \
	-illum -z -columns -C -r -g20 -g60 -g85 -ior -base -H -summary -curve \
	-polar -o -M -defaults
# the old names still work, each with a note, and read the same; options
# may follow the files
flopfit -interp quad -angles 15,45,110 -norm peak -white d50/2 -primaries radiance \
	-select 'gold*' -exclude gold-metallic-paint2 -C mirror -ior 1.6 \
	-base sum -summary "$paints" >"$tmp/new.tsv" 2>"$tmp/new.err" || fail "new names"
flopfit "$paints" -f quad -a 15,45,110 -n peak -w d50/2 -p radiance -s 'gold*' \
	-x gold-metallic-paint2 -C mirror -i 1.6 -t sum -m >"$tmp/old.tsv" \
	2>"$tmp/old.err" || fail "old names"
cmp -s "$tmp/new.tsv" "$tmp/old.tsv" || fail "old names read differently"
[ "$(grep -c 'is an old name' "$tmp/old.err")" -eq 10 ] &&
	grep -q '^flopfit: -t is an old name: use -base$' "$tmp/old.err" ||
	fail "old name notes: $(cat "$tmp/old.err")"
grep -q 'old name' "$tmp/new.err" && fail "a note for a new name"
# messages name the option (refused writes ./out and ./err)
cd "$tmp" || exit 2
refused flopfit "-norm: unknown value 'x'" -norm x "$paints"
refused flopfit "-base: " -base x "$paints"
refused flopfit "-interp: unknown interpolant 'x'" -f x "$paints"
refused flopfit "-H, -summary, -curve, -polar and -o exclude each other" \
	-H -summary "$paints"
flopfit -defaults | grep -q -- "-interp pchip,quad -angles all" || fail "-defaults"
# the paper's normalisation by default: C_max is the perfect diffuser's 1
flopfit -defaults | grep -q -- "-norm white" || fail "-defaults: -norm white"
near "$(col "$tmp/all.tsv" silver-metallic-paint pchip cmax)" 1 0 "default C_max"
# -n peak: the brightest channel of silver (L* 108.56 at 15) is above 1
flopfit -norm peak -select silver-metallic-paint "$paints" >"$tmp/peak.tsv"
awk -v m="$(col "$tmp/peak.tsv" silver-metallic-paint pchip cmax)" \
	'BEGIN { exit !(m > 1.1) }' || fail "-n peak C_max"

# ---- tables for plotting: -curve and -polar -------------------------------------
flopfit -curve 5 -select pearl-paint "$paints" >"$tmp/curve.tsv" || fail "-curve"
[ "$(head -n 1 "$tmp/curve.tsv")" = "$(printf 'sample\tfit\tgamma\tL\ta\tb')" ] ||
	fail "-curve header"
# six readings, and per fit 15, 20, .., 110 (20 rows)
[ "$(awk -F '\t' '$2 == "reading"' "$tmp/curve.tsv" | wc -l)" -eq 6 ] ||
	fail "-curve readings"
[ "$(awk -F '\t' '$2 == "pchip"' "$tmp/curve.tsv" | wc -l)" -eq 20 ] ||
	fail "-curve pchip rows"
[ "$(awk -F '\t' 'NR > 1 && $2 != "reading" && $2 != "pchip"' "$tmp/curve.tsv" |
	wc -l)" -eq 0 ] || fail "-curve shows the default only"
# every curve passes through the fitted readings (pearl L* at 45 = 54.88)
flopfit -curve 5 -interp all -angles 15,45,110 -select pearl-paint "$paints" >"$tmp/c3.tsv" ||
	fail "-curve -f all"
for f in pchip quad lngamma; do
	near "$(awk -F '\t' -v f=$f '$2 == f && $3 == 45 { print $4 }' "$tmp/c3.tsv")" \
		54.88 1e-6 "-curve $f through L*45"
done
# the default curve keeps every fitted reading of every paint (L*, a*, b*
# within 0.01); green's L* 17.04 at 110 among them, which the paper's hold
# moves to 7.07
flopfit -curve 5 "$paints" | awk -F '\t' '
	$2 == "reading" && $3 > 0 { r[$1, $3] = $4 " " $5 " " $6 }
	$2 == "pchip" { c[$1, $3] = $4 " " $5 " " $6 }
	END { for (k in r) { split(r[k], a, " "); split(c[k], b, " "); n++
		for (i = 1; i <= 3; i++) { d = a[i] - b[i]; if (d < 0) d = -d
			if (!(k in c) || d > 0.01) bad++ } }
		exit !(n == 85 && bad == 0) }' || fail "default curves through every reading"
near "$(flopfit -curve 5 -select green-metallic-paint "$paints" |
	awk -F '\t' '$2 == "pchip" && $3 == 110 { print $4 }')" 17.04 0.01 "green L*110"
near "$(flopfit -curve 5 -interp quad -angles 15,45,110 -select green-metallic-paint "$paints" |
	awk -F '\t' '$2 == "quad" && $3 == 110 { print $4 }')" 7.07 0.01 "the paper's hold at 110"
# a mirror coat of the standard's index: at the specular view the mirror
# column is the standard's Fresnel reflectance at 45 degrees (0.059708)
flopfit -interp lngamma -select pearl-paint -C mirror -ior 1.567 -polar 45 "$paints" \
	>"$tmp/polar.tsv" || fail "-polar"
[ "$(wc -l <"$tmp/polar.tsv")" -eq 180 ] || fail "-polar rows: 179 views + header"
near "$(awk -F '\t' '$3 == 45 { print $8 }' "$tmp/polar.tsv")" 0.059708 1e-6 \
	"-polar mirror at 45"
# at the instrument's geometry (light at 45, view at 45 - 45 = 0: aspecular
# 45) the coated base is the bare base coat (-t through reproduces readings)
flopfit -interp lngamma -select pearl-paint -polar 45 "$paints" >"$tmp/bare.tsv" ||
	fail "-polar without coat"
near "$(awk -F '\t' '$3 == 0 { print $4 }' "$tmp/polar.tsv")" \
	"$(awk -F '\t' '$3 == 0 { print $4 }' "$tmp/bare.tsv")" 1e-6 \
	"coated base at the instrument geometry"
# a glossy coat of 20 degree gloss 60 puts a lobe at the specular view
flopfit -interp lngamma -select pearl-paint -g20 60 -polar 45 "$paints" >"$tmp/gl.tsv" ||
	fail "-g20 60 -polar"
awk -F '\t' '$3 == 45 { s = $7 } $3 == 35 { o = $7 }
	END { exit !(s > 100 * o && s > 1) }' "$tmp/gl.tsv" || fail "glossy lobe peak"

# absent WHAT PATH...: none of the (globbed) paths exists
absent() {
	what=$1; shift
	for f in "$@"; do [ -e "$f" ] && fail "$what: $f"; done
	return 0
}

# ---- Radiance materials: -o -------------------------------------------------------
(cd "$tmp" && flopfit -select silver-metallic-paint -g20 60 -M silver60 -o silver.rad \
	"$paints") || fail "-o"
grep -q '^void BRTDfunc silver60$' "$tmp/silver.rad" || fail "-o material name"
grep -q '^10 coat_mirror coat_mirror coat_mirror 0 0 0 coat_r coat_g coat_b flop.cal$' \
	"$tmp/silver.rad" || fail "-o strings"
grep -q 'alpha 0.00868.*20 deg gloss 60.00' "$tmp/silver.rad" ||
	fail "-o gloss comment: $(grep alpha "$tmp/silver.rad")"
# 67 reals (9 diffuse, 23 fixed, 35 for the cubic through 5 angles):
# count the words after the "67"
n=$(awk '/^67 / { on = 1 } on { for (i = 1; i <= NF; i++) c++ } END { print c - 1 }' \
	"$tmp/silver.rad")
[ "$n" -eq 67 ] || fail "-o real count $n"
absent "-o left a temporary file" "$tmp"/silver.rad.*
# without a coat: the base-coat functions and 37 reals
flopfit -select silver-metallic-paint -o - "$paints" >"$tmp/base.rad" || fail "-o -"
grep -q '^10 0 0 0 0 0 0 flop_r flop_g flop_b flop.cal$' "$tmp/base.rad" ||
	fail "-o base coat"
grep -q '^67 ' "$tmp/base.rad" || fail "-o base reals"
# every paint, one material each
flopfit -C mirror -o "$tmp/all.rad" "$paints" || fail "-o all"
[ "$(grep -c '^void BRTDfunc' "$tmp/all.rad")" -eq 17 ] || fail "-o 17 materials"
# coat usage errors: exit 1, nothing written
badopt() {  # message, options...
	msg=$1; shift
	rm -f "$tmp/x.rad"
	flopfit "$@" -o "$tmp/x.rad" "$paints" >"$tmp/out" 2>"$tmp/err"
	rc=$?
	[ $rc -eq 1 ] || fail "$*: exit $rc, expected 1"
	[ -e "$tmp/x.rad" ] && fail "$*: wrote the material"
	grep -qF -- "$msg" "$tmp/err" || fail "$*: message '$(cat "$tmp/err")'"
}
badopt "flopfit: -g20: G20 gloss 95 is out of reach of a coat of index 1.5" -g20 95
badopt "flopfit: -r: 0.00001 is out of range [0.0001, 1]" -r 0.00001
badopt "one clear coat only" -C mirror -r 0.1
badopt "unknown coat 'glossy'" -C glossy
badopt "unknown base-coat form 'over'" -C mirror -t over
badopt "-M: 17 samples, one material name" -M one
badopt "exclude each other" -curve 5
absent "a temporary file was left" "$tmp"/x.rad*
# bad input with -o: the file:line message, and no material file
printf 'p,illum,as,L,a,b\np,45,15,90,1,2\np,45,45,5O,3,4\np,45,110,20,5,6\n' >"$tmp/badnum.csv"
(cd "$tmp" && flopfit -C mirror -o bad.rad badnum.csv >/dev/null 2>"$tmp/err")
[ $? -eq 1 ] || fail "bad input with -o: exit status"
grep -qF "flopfit: badnum.csv:3: L*: '5O' is not a number" "$tmp/err" ||
	fail "bad input with -o: message '$(cat "$tmp/err")'"
absent "bad input with -o wrote a file" "$tmp"/bad.rad*
if [ -d /proc/self ] && [ "$(id -u)" -ne 0 ]; then
	mkdir "$tmp/ro" && chmod 555 "$tmp/ro"
	flopfit -o "$tmp/ro/x.rad" "$paints" >/dev/null 2>"$tmp/err"
	[ $? -eq 2 ] || fail "unwritable folder: exit 2"
	chmod 755 "$tmp/ro"
fi

# ---- bad input: message with file:line, exit 1, nothing on stdout ------------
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
H='sample,illum,aspecular,L,a,b\n'
bad few.csv "2: sample 'p' has 2 aspecular angles at 45 degree illumination, at least 3 are needed" \
	"${H}p,45,15,90,1,2\np,45,45,50,3,4\n"
bad dup.csv "4: duplicate aspecular angle 45 for sample 'p' at 45 degree illumination (also at line 3)" \
	"${H}p,45,15,90,1,2\np,45,45,50,3,4\np,45,45,20,5,6\n"
bad num.csv "3: L*: '5O' is not a number" \
	"${H}p,45,15,90,1,2\np,45,45,5O,3,4\np,45,110,20,5,6\n"
bad geom.txt "3: unknown geometry label '45xs45'" \
	'p geom L a b\np 45as15 90 1 2\np 45xs45 50 3 4\np 45as110 20 5 6\n'
bad col.csv "1: column '45asfoo_L': cannot interpret it (unknown quantity 'asfoo l')" \
	'sample,45as15_L,45as15_a,45as15_b,45asfoo_L\n'
bad empty.csv "1: no readings" ''
bad az.txt "3: out-of-plane geometry '45as25az90' is not supported" \
	'p geom L a b\np 45as15 1 2 3\np 45as25az90 4 5 6\n'
bad fields.csv "3: expected 6 fields, found 7" "${H}p,45,15,90,1,2\np,45,45,50,3,4,5\n"
printf "${H}p,45,15,90,1,2\np,45,45,50,3,4\np,45,75,20,5,6\n" >"$tmp/noangle.csv"
flopfit "$tmp/noangle.csv" >/dev/null || fail "no 110 reading: the default fits"
(cd "$tmp" && flopfit -angles 15,45,110 noangle.csv >"$tmp/out" 2>"$tmp/err")
[ $? -eq 1 ] && [ ! -s "$tmp/out" ] && grep -qF "flopfit: noangle.csv:2: sample 'p' has no reading at aspecular angle 110" \
	"$tmp/err" || fail "-a 15,45,110 without a 110 reading: '$(cat "$tmp/err")'"
bad horizon.csv "2: aspecular angle 140 puts the detector below the horizon" \
	"${H}p,45,140,90,1,2\n"
bad headerless.csv "1: readings without a header line" 'p,45,15,90,1,2\n'
# usage errors and system errors
flopfit -interp cubic "$paints" >/dev/null 2>"$tmp/err"
[ $? -eq 1 ] && grep -q "unknown interpolant 'cubic'" "$tmp/err" || fail "-f cubic"
flopfit -angles 15,45 "$paints" >/dev/null 2>&1
[ $? -eq 1 ] || fail "-a with two angles"
flopfit -angles 15,x,110 "$paints" >/dev/null 2>&1
[ $? -eq 1 ] || fail "-a malformed"
flopfit -select nothing "$paints" >/dev/null 2>&1
[ $? -eq 1 ] || fail "-s matching nothing"
flopfit -q "$paints" >/dev/null 2>&1
[ $? -eq 1 ] || fail "unknown option"
flopfit "$tmp/missing.csv" >/dev/null 2>"$tmp/err"
[ $? -eq 2 ] && grep -q "cannot open" "$tmp/err" || fail "missing file exit 2"
if [ -w /dev/full ]; then
	flopfit "$paints" >/dev/full 2>/dev/null
	[ $? -eq 2 ] || fail "write error exit 2"
fi

[ $fails -eq 0 ] || { echo "$fails failure(s)"; exit 1; }
echo "flopfit: all checks passed"
