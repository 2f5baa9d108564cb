#!/bin/sh
# glossfit: solved parameters checked by measuring them again with
# glossmeter, the Radiance files it writes, the region dumps, and bad
# targets and options (a message, exit 1, no file).  Run with glossfit and
# glossmeter on PATH and TOP = the repository root.
. "$TOP/tests/tools/lib.sh"
# field NAME of the second line of a TSV file
col() {
	awk -F '\t' -v n="$2" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == n) c = i }
		NR == 2 && c { print $c }' "$1"
}

# value of instrument ID measured by glossmeter with the given options
meter() {  # id, glossmeter options...
	id=$1; shift
	glossmeter "$@" -i "$id" | awk -F '\t' 'NR == 2 { print $3 }'
}

# ---- one target: the roughness, measured again -----------------------------
glossfit -m ward-gmd -s 0.05 -t d523-20 80 >"$tmp/a.tsv" 2>"$tmp/err" ||
	fail "fit G20 80: $(cat "$tmp/err")"
[ -s "$tmp/err" ] && fail "unexpected stderr: $(cat "$tmp/err")"
[ "$(head -n 1 "$tmp/a.tsv" | cut -f 1-5)" = \
	"$(printf 'model\tspec\tspec_err\talpha_x\talpha_x_err')" ] || fail "header"
[ "$(col "$tmp/a.tsv" spec_err)" = - ] || fail "a fixed quantity has no error"
a=$(col "$tmp/a.tsv" alpha_x)
near "$(col "$tmp/a.tsv" G20)" 80 0.005 "G20 of the fit"
near "$(meter d523-20 -m ward-gmd -s 0.05 -r "$a")" 80 0.01 "glossmeter at alpha $a"
# the uncertainty: a reading good to 0.01 GU, at this slope
u=$(col "$tmp/a.tsv" alpha_x_err)
awk -v u="$u" -v a="$a" 'BEGIN { exit !(u > 0 && u < 0.01 * a) }' ||
	fail "alpha uncertainty $u"

# other models and instruments
for c in "phong d523-60 20" "ward e430-30 40" "ward-duer d523-85 5" \
	"cook-torrance d523-60 50" "ggx e430-doi 60"; do
	set -- $c
	glossfit -m "$1" -t "$2" "$3" >"$tmp/c.tsv" 2>"$tmp/err" ||
		{ fail "$c: $(cat "$tmp/err")"; continue; }
	q=$(head -n 1 "$tmp/c.tsv" | cut -f 4)
	v=$(col "$tmp/c.tsv" "$q")
	near "$(meter "$2" -m "$1" -r "$v")" "$3" 0.01 "$c: glossmeter at $q $v"
done

# ---- two targets: specularity and roughness ---------------------------------
glossfit -t d523-20 100 -t e430-20 60 -i d523-60 >"$tmp/two.tsv" 2>"$tmp/err" ||
	fail "haze tile: $(cat "$tmp/err")"
s=$(col "$tmp/two.tsv" spec)
a=$(col "$tmp/two.tsv" alpha_x)
near "$(meter d523-20 -s "$s" -r "$a")" 100 0.01 "haze tile G20"
near "$(meter e430-20 -s "$s" -r "$a")" 60 0.01 "haze tile H20"
near "$(col "$tmp/two.tsv" G60)" "$(meter d523-60 -s "$s" -r "$a")" 0.002 \
	"-i reading"
# the same with the quantities named
glossfit -t d523-20 100 -t e430-20 60 -fit spec,rough >"$tmp/two2.tsv" ||
	fail "-fit spec,rough"
near "$(col "$tmp/two2.tsv" alpha_x)" "$a" 1e-6 "-fit spec,rough"
# nested the other way round (the roughness inside): the same answer
# within the uncertainties
glossfit -t d523-20 100 -t e430-20 60 -fit rough,spec >"$tmp/two3.tsv" ||
	fail "-fit rough,spec"
near "$(col "$tmp/two3.tsv" alpha_x)" "$a" 2e-5 "-fit rough,spec: alpha_x"
near "$(col "$tmp/two3.tsv" spec)" "$s" 2e-4 "-fit rough,spec: spec"

# ---- cross-model equivalence ------------------------------------------------
g60=$(meter d523-60 -m ward-gmd -r 0.05)
glossfit -m phong -like ward-gmd -r 0.05 >"$tmp/like.tsv" || fail "-like"
n=$(col "$tmp/like.tsv" exponent)
near "$(meter d523-60 -m phong -r "$n")" "$g60" 0.01 "phong like ward-gmd"
near "$(col "$tmp/like.tsv" G60)" "$g60" 0.006 "-like target"
# colour and specularity given before -like belong to both
glossfit -m ward -d 0.2 0.3 0.4 -s 0.1 -like ward-gmd -r 0.02 -match d523-20 \
	>"$tmp/like2.tsv" || fail "-like -match"
a=$(col "$tmp/like2.tsv" alpha_x)
near "$(meter d523-20 -m ward -d 0.2 0.3 0.4 -s 0.1 -r "$a")" \
	"$(meter d523-20 -m ward-gmd -d 0.2 0.3 0.4 -s 0.1 -r 0.02)" 0.01 \
	"ward like ward-gmd at 20 deg"

# ---- Radiance files ----------------------------------------------------------
(cd "$tmp" && glossfit -t d523-20 80 -o tile.rad -n tile80 >a.tsv) ||
	fail "-o plastic"
a=$(col "$tmp/a.tsv" alpha_x)
grep -q '^# glossfit -t d523-20 80 -o tile.rad -n tile80$' "$tmp/tile.rad" ||
	fail "command line in the file"
grep -q '^# 20 deg specular gloss 80.00.. (target 80)$' "$tmp/tile.rad" ||
	fail "reading in the file"
awk '!/^#/ && NF' "$tmp/tile.rad" | tr '\n' ' ' >"$tmp/prim"
read -r mod type id ns ni nr r g b sp ro rest <"$tmp/prim"
[ "$mod $type $id $ns $ni $nr" = "void plastic tile80 0 0 5" ] ||
	fail "plastic layout: $(cat "$tmp/prim")"
near "$ro" "$a" 1e-10 "plastic roughness = alpha_x"
near "$sp" 0.05 0 "plastic spec"
[ -z "${rest:-}" ] || fail "trailing tokens: $rest"

glossfit -m phong -d 0.6 0.1 0.1 -s 0.4 -metal -t d523-60 20 -o - >"$tmp/ph.rad" ||
	fail "-o -"
grep -q '^model' "$tmp/ph.rad" && fail "-o - also printed the table"
awk '!/^#/ && NF' "$tmp/ph.rad" | tr '\n' ' ' >"$tmp/prim"
read -r mod type id ns f file ni nr r g b sp n rest <"$tmp/prim"
[ "$type $ns $f $file $ni $nr" = "metfunc 2 phong phong.cal 0 5" ] ||
	fail "metfunc layout: $(cat "$tmp/prim")"
near "$(meter d523-60 -m phong -d 0.6 0.1 0.1 -s 0.4 -metal -r "$n")" 20 0.01 \
	"exponent from the file"
[ -f "$TOP/cal/phong.cal" ] || fail "the file names a shipped cal file"

glossfit -m ward -r 0.02 -ry 0.1 -u 0 1 0 -o "$tmp/aniso.rad" >/dev/null ||
	fail "anisotropic ward, no target"
awk '!/^#/ && NF' "$tmp/aniso.rad" | tr '\n' ' ' >"$tmp/prim"
read -r mod type id ns f file ni nr r g b sp ax ay ux uy uz rest <"$tmp/prim"
[ "$type $f $file $nr $ax $ay $ux $uy $uz" = \
	"plasfunc ward ward.cal 9 0.02 0.1 0 1 0" ] ||
	fail "anisotropic ward layout: $(cat "$tmp/prim")"
glossfit -m ward-gmd -r 0.02 -ry 0.1 -o "$tmp/p2.rad" >/dev/null || fail "plastic2"
grep -q '^void plastic2 material$' "$tmp/p2.rad" || fail "plastic2 type"
grep -q '^4 1 0 0 \.$' "$tmp/p2.rad" || fail "plastic2 strings"
glossfit -m cook-torrance -r 0.1 -o "$tmp/ct.rad" >/dev/null || fail "ct"
grep -q '^2 cook_torrance microfacet.cal$' "$tmp/ct.rad" || fail "ct strings"
grep -q '^6 0.5 0.5 0.5 1 0.1 1.5$' "$tmp/ct.rad" || fail "ct reals"

# ---- the region dump ----------------------------------------------------------
# a black base: the diffuse part is integrated apart, without regions
glossfit -r 0.003 -d 0 0 0 -i d523-20 -regions "$tmp/reg.tsv" >"$tmp/r.tsv" ||
	fail "-regions"
nreg=$(awk '!/^#/' "$tmp/reg.tsv" | wc -l)
grep -q "^# d523-20, receptor at offset 0: outer integral over the source, $nreg regions" \
	"$tmp/reg.tsv" || fail "regions header: $(head -n 1 "$tmp/reg.tsv")"
# the regions tile the 0.75 x 2.5 degree source and add up to the lobe's
# flux, here all of it
awk -F '\t' '/^# d523/ { split($0, w, "flux "); flux = w[2] }
	!/^#/ { area += ($2 - $1) * ($4 - $3); sum += $5 }
	END { exit !(area > 0.75 * 2.5 * 0.999 && area < 0.75 * 2.5 * 1.001 &&
		(sum - flux)^2 < (1e-7 * flux)^2) }' "$tmp/reg.tsv" ||
	fail "regions do not tile the source or add up to the flux"

# ---- one inner integral's regions ----------------------------------------------
# light from a source point 0.3 deg in and 1 deg across reflects, on a flat
# sample, to the receptor point (-0.3, -1) deg: the mirror point
glossfit -s 1 -r 0.002 -d 0 0 0 -i d523-60 -inner-regions "$tmp/in.tsv" \
	-inner-at 0.3 1 >/dev/null || fail "-inner-regions"
nreg=$(awk '!/^#/' "$tmp/in.tsv" | wc -l)
grep -q "^# d523-60, receptor at offset 0: inner integral over the receptor for the source point (0.3, 1) deg, $nreg regions adding up to" \
	"$tmp/in.tsv" || fail "inner regions header: $(head -n 1 "$tmp/in.tsv")"
# the regions tile the 4.4 x 11.7 degree receptor, add up to the integral
# (near 1 for a pure narrow lobe), and the smallest lies at the mirror point
awk -F '\t' 'NR == 1 { split($0, w, "adding up to "); total = w[2] + 0 }
	NR == 2 { split($0, f, " "); mx = f[3]; my = f[4]; dx = f[6]; dy = f[7] }
	!/^#/ { a = ($2 - $1) * ($4 - $3); area += a; sum += $5
		if (min == "" || a < min) { min = a; cx = ($1 + $2) / 2; cy = ($3 + $4) / 2 } }
	END { d = (cx - mx) / dx; e = (cy - my) / dy
		exit !(area > 4.4 * 11.7 * 0.999999 && area < 4.4 * 11.7 * 1.000001 &&
		(sum - total)^2 < (1e-7 * total)^2 && total > 0.999 && total < 1.001 &&
		(mx + 0.3)^2 < 1e-12 && (my + 1)^2 < 1e-12 && d * d + e * e < 100) }' \
	"$tmp/in.tsv" || fail "inner regions: no tiling, wrong sum or mirror point"
# E430: the source image overfills the receptor, so the source is inside
glossfit -r 0.0005 -i e430-doi -inner-regions "$tmp/in2.tsv" >/dev/null &&
	grep -q "inner integral over the source for the receptor point (0, 0) deg" \
	"$tmp/in2.tsv" || fail "E430 inner regions: $(head -n 1 "$tmp/in2.tsv")"
# an outer point off the aperture: a message, exit 1, no file
glossfit -i d523-60 -inner-regions "$tmp/in3.tsv" -inner-at 0.5 0 \
	>/dev/null 2>"$tmp/err"
[ $? -eq 1 ] || fail "-inner-at off the source: not exit 1"
grep -q "^glossfit: the outer point (0.5, 0) deg lies outside the source (0.75 x 2.5 deg)$" \
	"$tmp/err" || fail "-inner-at off the source: '$(cat "$tmp/err")'"
[ -e "$tmp/in3.tsv" ] && fail "-inner-at off the source: a file was written"

# ---- bad targets: message with the reachable range, exit 1, no file ---------
bad() {  # name, expected message part, glossfit arguments...
	name=$1 msg=$2; shift 2
	rm -f "$tmp/out.rad"
	printf 'old\n' >"$tmp/keep.rad"
	(cd "$tmp" && glossfit "$@" -o out.rad >"$tmp/out" 2>"$tmp/err")
	rc=$?
	[ $rc -eq 1 ] || fail "$name: exit $rc, expected 1"
	[ -s "$tmp/out" ] && fail "$name: output on stdout"
	[ -e "$tmp/out.rad" ] && fail "$name: a file was written"
	ls "$tmp" | grep -q '^out\.rad\.' && fail "$name: a temporary file was left"
	grep -qF -- "$msg" "$tmp/err" ||
		fail "$name: message '$(cat "$tmp/err")', expected '$msg'"
	(cd "$tmp" && glossfit "$@" -o keep.rad >/dev/null 2>&1)
	[ "$(cat "$tmp/keep.rad")" = old ] || fail "$name: overwrote a file"
}
bad reach "glossfit: 20 deg specular gloss 95 needs specularity >= 0.046" \
	-s 0.04 -t d523-20 95
bad reach2 "alpha_x from 2.121e-05 to 1 reads" -s 0.04 -t d523-20 95
bad twice "narrow-angle haze (28/32 deg) 1.5 is reached at more than one alpha_x" \
	-t e430-h2 1.5
bad twice2 "narrow the search range" -t e430-h2 1.5
bad flat "20 deg specular gloss 102.448 lies where the reading does not change with alpha_x" \
	-t d523-20 102.4476
bad resolve "lies where the reading hardly changes with alpha_x for ward-gmd with specularity 0.05: a reading good to 0.01 leaves alpha_x" \
	-t d523-20 102.447
bad tile "haze at 18.1/21.9 deg 150 is out of reach for ward-gmd with 20 deg specular gloss held at 100" \
	-t d523-20 100 -t e430-20 150
bad nan "glossfit: -t: 'nan' is not a number" -t d523-20 nan
bad unknown "glossfit: -t: unknown instrument 'd523-45'" -t d523-45 50
bad count "glossfit: 2 quantities to fit but 1 target" -fit spec,rough -t d523-20 50
bad model "unknown model 'plastik'" -m plastik -t d523-20 50
bad param "model 'phong' has no parameter 'alpha'" -m phong -fit alpha -t d523-20 50
bad range "glossfit: -range: spec is not being fitted" -range spec 0 1 -t d523-20 50
bad range2 "leaves its range" -range rough 0.001 5 -t d523-20 50
bad fresnel "no -o with -F" -F -t d523-20 50
bad lambert "model 'lambert' has no roughness parameter" -m lambert -s 0 -t d523-20 50
bad lambert2 "lambert has no specular lobe" -m lambert -s 0 -fit spec -t d523-20 50
bad three "glossfit: at most 2 targets" -t d523-20 1 -t d523-60 2 -t d523-85 3
bad like "-like takes its targets from the reference" -like phong -t d523-20 5

# a missing value
glossfit -t d523-20 >"$tmp/out" 2>"$tmp/err"
[ $? -eq 1 ] && grep -q "glossfit: -t needs 2 values (id value), got 1" "$tmp/err" ||
	fail "missing value: $(cat "$tmp/err")"

# usage, system errors
glossfit -t d523-20 80 -e 0.01 >"$tmp/old" 2>"$tmp/err" &&
	glossfit -t d523-20 80 -tol 0.01 >"$tmp/new" && cmp -s "$tmp/old" "$tmp/new" &&
	grep -q '^glossfit: -e is an old name: use -tol$' "$tmp/err" || fail "-e as -tol"
glossfit -t D523-20 80 >/dev/null || fail "-t D523-20"
help_lists glossfit -t -fit -range -like -match -i -tol -F -hsum -w -b -o -n -u \
	-regions -inner-regions -inner-at -H -list -m -d -s -r -p -metal
glossfit -list | grep -q '^e430-doi' || fail "-list"
glossfit -q >/dev/null 2>&1
[ $? -eq 1 ] || fail "unknown option"
glossfit -t d523-20 80 -o "$tmp/no/such/dir/x.rad" >/dev/null 2>"$tmp/err"
[ $? -eq 2 ] && grep -q "cannot create" "$tmp/err" || fail "unwritable -o: exit 2"
if [ -w /dev/full ]; then
	glossfit -t d523-20 80 >/dev/full 2>/dev/null
	[ $? -eq 2 ] || fail "write error exit 2"
fi

[ $fails -eq 0 ] || { echo "$fails failure(s)"; exit 1; }
echo "glossfit: all checks passed"
