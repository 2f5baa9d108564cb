#!/bin/sh
# glossmeter: output layout, readings against closed forms, sweeps, and bad
# input (one message, exit 1, nothing on stdout).  Run with glossmeter on
# PATH and TOP = the repository root.
. "$TOP/tests/tools/lib.sh"
# value of instrument ID in a reading table
value() { awk -F '\t' -v id="$2" '$1 == id { print $3 }' "$1"; }

# ---- the default reading: every instrument, a header, converged --------------
glossmeter -m ward-gmd -s 0.05 -r 0.03 -d 0.4 0.1 0.1 >"$tmp/all.tsv" ||
	fail "default reading exited $?"
head -1 "$tmp/all.tsv" | grep -q '^instrument	reading	value	error	evals	status	fresnel$' ||
	fail "header line: $(head -1 "$tmp/all.tsv")"
n=$(awk 'NR > 1' "$tmp/all.tsv" | wc -l)
[ "$n" -eq 9 ] || fail "expected 9 readings, got $n"
awk -F '\t' 'NR > 1 && ($6 != "converged" || $5 <= 0 || $4 < 0) { bad = 1 }
	END { exit bad }' "$tmp/all.tsv" || fail "a reading is not converged"
# D4039 is G60 - G20 of the same material
g20=$(value "$tmp/all.tsv" d523-20)
g60=$(value "$tmp/all.tsv" d523-60)
hi=$(value "$tmp/all.tsv" d4039)
near "$hi" "$(awk -v a="$g60" -v b="$g20" 'BEGIN { print a - b }')" 0.002 "d4039 = G60 - G20"

# ---- closed forms -----------------------------------------------------------
# Cook-Torrance as m -> 0 at the standard's index is the standard: 100.
glossmeter -m cook-torrance -r 1e-5 -p ior 1.567 -d 0 0 0 -i d523-20,d523-60,d523-85 \
	>"$tmp/std.tsv" || fail "standard exited $?"
for id in d523-20 d523-60 d523-85; do
	near "$(value "$tmp/std.tsv" $id)" 100 0.02 "standard at $id"
done
# ... and at n = 1.5 the Fresnel ratio of standards.md §3.
glossmeter -m cook-torrance -r 1e-5 -p ior 1.5 -d 0 0 0 -i d523-60 >"$tmp/n15.tsv"
near "$(value "$tmp/n15.tsv" d523-60)" 89.14 0.02 "n = 1.5 at 60 deg"
# A grey diffuser reads the same with either luminance weighting; a
# coloured one does not.
a=$(glossmeter -m lambert -d 0.5 0.5 0.5 -i d523-60 | value /dev/stdin d523-60)
b=$(glossmeter -m lambert -d 0.5 0.5 0.5 -i d523-60 -w radiance | value /dev/stdin d523-60)
near "$a" "$b" 1e-6 "grey diffuser, two weightings"
near "$a" "$(awk 'BEGIN { print 2.48 * 0.5 }')" 0.03 "diffuser at 60 deg (standards.md)"
c=$(glossmeter -m lambert -d 0.9 0.1 0.1 -i d523-60 -w radiance | value /dev/stdin d523-60)
d=$(glossmeter -m lambert -d 0.9 0.1 0.1 -i d523-60 | value /dev/stdin d523-60)
awk -v c="$c" -v d="$d" 'BEGIN { exit !(c > d * 1.1) }' || fail "red weighting: $c vs $d"
# Fresnel scaling multiplies the lobe by F(1.567, 60) = 0.100056 (stated).
u=$(glossmeter -m ward-gmd -s 1 -r 1e-4 -d 0 0 0 -i d523-60 | value /dev/stdin d523-60)
f=$(glossmeter -m ward-gmd -s 1 -r 1e-4 -d 0 0 0 -i d523-60 -F | value /dev/stdin d523-60)
near "$(awk -v u="$u" -v f="$f" 'BEGIN { print f / u }')" 0.100056 1e-5 "Fresnel scale"
glossmeter -m ward-gmd -F -H -i d523-60 | grep -q 'Fresnel scaling: specular part' ||
	fail "-H does not state the Fresnel scaling"
glossmeter -m ward-gmd -F -i d523-60 | awk -F '\t' 'NR == 2 { exit !($7 == 0.100056) }' ||
	fail "the fresnel column does not state F(1.567, 60)"
glossmeter -m ward-gmd -i d523-60 | awk -F '\t' 'NR == 2 { exit !($7 == 1) }' ||
	fail "the fresnel column without -F"

# ---- sides, sweeps, custom geometry -------------------------------------------
glossmeter -s 0.05 -r 0.02 -i e430-h2 -sides >"$tmp/sides.tsv"
awk -F "\t" 'NR == 2 { m = ($8 + $9) / 2; d = $3 - m; if (d < 0) d = -d; exit !(d < 1e-5) }' \
	"$tmp/sides.tsv" || fail "haze is not the mean of its sides"
glossmeter -s 0.05 -i d523-20 -sweep rough 0.001 0.1 5 >"$tmp/sweep.tsv"
[ "$(wc -l <"$tmp/sweep.tsv")" -eq 6 ] || fail "sweep rows"
awk -F '\t' 'NR > 2 && $2 > prev + 1e-6 { bad = 1 } { prev = $2 } END { exit bad }' \
	"$tmp/sweep.tsv" || fail "20 deg gloss rises with roughness"
awk -F '\t' 'NR == 2 { exit !($1 == 0.001) } ' "$tmp/sweep.tsv" || fail "sweep starts at lo"
awk -F '\t' 'NR == 6 { exit !($1 == 0.1) } ' "$tmp/sweep.tsv" || fail "sweep ends at hi"
# a receptor crossing the horizon reads, converged
glossmeter -g 80 -R 30 10 -s 0.05 -r 0.05 >"$tmp/hz.tsv" || fail "horizon receptor exited $?"
grep -q 'custom.*converged' "$tmp/hz.tsv" || fail "custom geometry"

# ---- an undefined reading: a status, a reason, no number, exit 1 -------------
# a sharp lobe tilted 9 degrees misses the DOI receptor altogether
glossmeter -m phong -i e430-doi -r 8000 -s 1 -tilt -9 -sides >"$tmp/un.tsv" \
	2>"$tmp/un.err"
rc=$?
[ "$rc" -eq 1 ] || fail "undefined DOI: exit $rc"
grep -qi 'nan\|inf' "$tmp/un.tsv" && fail "undefined DOI prints $(cat "$tmp/un.tsv")"
awk -F '\t' 'NR == 2 { exit !($3 == "-" && $4 == "-" && $6 == "undefined" &&
	$8 == "-" && $9 == "-") }' "$tmp/un.tsv" || fail "undefined DOI row: $(cat "$tmp/un.tsv")"
grep -q "^glossmeter: e430-doi: DOI is undefined: specular flux .* of the standard's$" \
	"$tmp/un.err" || fail "undefined DOI message: $(cat "$tmp/un.err")"

# ---- bad input: one message, exit 1, nothing on stdout ------------------------
bad() {  # description, arguments...
	what=$1; shift
	glossmeter "$@" >"$tmp/out" 2>"$tmp/err"
	rc=$?
	[ "$rc" -eq 1 ] || fail "$what: exit $rc"
	# one message (a usage error adds the hint to --help after it)
	[ "$(wc -l <"$tmp/err")" -eq 1 ] ||
		{ [ "$(wc -l <"$tmp/err")" -eq 2 ] &&
		tail -1 "$tmp/err" | grep -q -- "'glossmeter --help' lists"; } ||
		fail "$what: $(cat "$tmp/err")"
	head -1 "$tmp/err" | grep -q '^glossmeter: ' ||
		fail "$what: message '$(cat "$tmp/err")'"
	[ ! -s "$tmp/out" ] || fail "$what: wrote to stdout"
}
bad "unknown model" -m plastik
bad "unknown instrument" -i d523-61
bad "parameter out of range" -r 2
bad "parameter not a number" -r abc
bad "NaN" -s nan
bad "colour missing" -d 0.5 0.5
bad "angle 90" -g 90
bad "angle beyond 90" -g 120
bad "aperture wider than the hemisphere" -R 200 3
bad "source below the horizon" -g 89.8
bad "unknown option" -q
bad "no roughness for lambert" -m lambert -r 0.1
bad "spec for lambert" -m lambert -s 0.1
bad "unknown parameter" -p beta 1
bad "sweep of nothing" -sweep beta 0.1 1 3
bad "fractional step count" -sweep rough 0.01 0.1 2.5

# ---- renamed options ------------------------------------------------------
# -o is the output file, whole or not at all; a number there is refused
# with the new name of the offset
glossmeter -m ward -s 0.05 -r 0.01 -i d523-60 >"$tmp/std.tsv"
glossmeter -m ward -s 0.05 -r 0.01 -i d523-60 -o "$tmp/o.tsv" >"$tmp/out" ||
	fail "-o file exited $?"
cmp -s "$tmp/std.tsv" "$tmp/o.tsv" && [ ! -s "$tmp/out" ] ||
	fail "-o file differs from standard output"
glossmeter -o 2 -i custom 2>"$tmp/err" >"$tmp/out"
[ $? -eq 1 ] && grep -q "the aspecular offset is -offset 2" "$tmp/err" ||
	fail "-o number: $(cat "$tmp/err")"
glossmeter -offset 2 -s 0.05 -r 0.05 >"$tmp/off2" &&
	glossmeter -offset 0 -s 0.05 -r 0.05 >"$tmp/off0" &&
	grep -q '^custom	' "$tmp/off2" && ! cmp -s "$tmp/off0" "$tmp/off2" || fail "-offset"
glossmeter -i d523-20 -o "$tmp/no/such/dir/x.tsv" 2>"$tmp/err"
[ $? -eq 2 ] || fail "unwritable -o: exit 2"
# the old names still work, with a note
glossmeter -m ward-gmd -r 0.01 -s 1 -d 0 0 0 -i d523-60 -rtol 1e-6 -atol 0 \
	>"$tmp/new.tsv" 2>"$tmp/err" && [ ! -s "$tmp/err" ] || fail "-rtol -atol"
glossmeter -m ward-gmd -r 0.01 -s 1 -d 0 0 0 -i d523-60 -t 1e-6 -a 0 \
	>"$tmp/old.tsv" 2>"$tmp/err" || fail "old -t -a"
cmp -s "$tmp/new.tsv" "$tmp/old.tsv" || fail "-t -a read differently"
grep -q '^glossmeter: -t is an old name: use -rtol$' "$tmp/err" &&
	grep -q '^glossmeter: -a is an old name: use -atol$' "$tmp/err" ||
	fail "old name notes: $(cat "$tmp/err")"
# instrument ids in any case; one -list for glossmeter and glossfit
glossmeter -i D523-20,E430-DOI | awk 'NR > 1 { print $1 }' | tr '\n' ' ' |
	grep -q '^d523-20 e430-doi $' || fail "-i D523-20,E430-DOI"
glossmeter -list >"$tmp/list1" && glossfit -list >"$tmp/list2" &&
	cmp -s "$tmp/list1" "$tmp/list2" || fail "-list differs from glossfit's"
grep -q '^d523-60	G60	.*theta 60	source 0.75 x 2.5	receptor 4.4 x 11.7' "$tmp/list1" &&
	grep -q '^ward-gmd	' "$tmp/list1" && grep -q '	-p alpha_x	' "$tmp/list1" ||
	fail "-list lacks instruments or models"

# messages that name the option and the count
glossmeter -d 0.5 0.5 2>"$tmp/err"
grep -q '^glossmeter: -d needs 3 numbers, got 2$' "$tmp/err" ||
	fail "-d count message: $(cat "$tmp/err")"
glossmeter -q 2>"$tmp/err"
grep -q '^glossmeter: unknown option -q$' "$tmp/err" ||
	fail "unknown option message: $(cat "$tmp/err")"

# -h and --help print the usage and every option with a sentence
help_lists glossmeter -m -d -s -r -ry -p -metal -i -F -rtol -atol -b -w -sides \
	-hsum -g -S -R -offset -std -rot -tilt -sweep -lin -log -H -list -o

echo "glossmeter.sh: $fails fails"
[ "$fails" -eq 0 ]
