#!/bin/sh
# glossmeter FILE: the materials glossfit and flopfit write read back at
# their targets (the fit's tolerance: accepted within tol/2 of the target,
# -tol 0.01 by default), a plastic2 as glossfit reports it, and glossfit
# -like FILE.  Run with the tools on PATH and TOP the repository root.
. "$TOP/tests/tools/lib.sh"
value() { awk -F '\t' -v id="$2" '$1 == id { print $3 }' "$1"; }
RAYPATH=$TOP/cal
export RAYPATH
cd "$tmp" || exit 1

# Radiance's plastic from a 20-degree target
glossfit -m ward-gmd -s 0.05 -t d523-20 80 -o a.rad >/dev/null || fail "glossfit a.rad"
glossmeter a.rad -i d523-20 >a.tsv || fail "glossmeter a.rad exited $?"
near "$(value a.tsv d523-20)" 80 0.005 "plastic read back"

# a function material (plasfunc with phong.cal) through the .cal evaluator
glossfit -m phong -s 0.05 -t d523-60 20 -o ph.rad >/dev/null || fail "glossfit ph.rad"
glossmeter ph.rad -i d523-60 >ph.tsv || fail "glossmeter ph.rad exited $?"
near "$(value ph.tsv d523-60)" 20 0.005 "plasfunc read back"

# plastic2 along its orientation: the readings glossfit reports for it
glossfit -m ward-gmd -s 0.05 -r 0.02 -ry 0.1 -u 0 1 0 -i d523-20,d523-60 \
	-o p2.rad >p2fit.tsv || fail "glossfit p2.rad"
grep -q '^void plastic2 ' p2.rad || fail "glossfit -ry wrote no plastic2"
glossmeter p2.rad -i d523-20,d523-60 >p2.tsv || fail "glossmeter p2.rad exited $?"
for c in G20 G60; do
	want=$(awk -F '\t' -v c=$c 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == c) k = i }
		NR == 2 { print $k }' p2fit.tsv)
	id=d523-${c#G}
	near "$(value p2.tsv $id)" "$want" 0.001 "plastic2 $c as glossfit reports it"
done
# turned a quarter, the lobe reads as the model turned a quarter
glossmeter p2.rad -i d523-20 -rot 90 >p2r.tsv
glossmeter -m ward-gmd -s 0.05 -r 0.02 -ry 0.1 -rot 90 -i d523-20 >p2m.tsv
near "$(value p2r.tsv d523-20)" "$(value p2m.tsv d523-20)" 1e-9 "plastic2 turned"

# flopfit's BRTDfunc: its clear coat's first surface is fitted to G20 60;
# the whole paint reads that plus what the base coat sends into the
# receptor (positive, a few GU at most)
flopfit -s gold-metallic-paint -g20 60 -o gold.rad \
	"$TOP/tests/data/paints/derived_multiangle_lab.csv" 2>/dev/null || fail "flopfit gold.rad"
glossmeter gold.rad -i d523-20 >gold.tsv || fail "glossmeter gold.rad exited $?"
g=$(value gold.tsv d523-20)
awk -v g="$g" 'BEGIN { exit !(g > 59.995 && g < 63) }' ||
	fail "BRTDfunc G20 $g is not 60 plus a base-coat share"

# -like FILE: another model that reads as the file's material
glossfit -m phong -like a.rad -match d523-20 >like.tsv || fail "glossfit -like a.rad exited $?"
awk -F '\t' 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "G20") k = i }
	NR == 2 { print $k }' like.tsv >like.g20
near "$(cat like.g20)" 80 0.005 "phong -like a.rad"

# the file holds the material; options of a model do not mix with it
refused glossmeter "the material comes from the file" -s 0.1 a.rad

echo "readback.sh: $fails fails"
[ "$fails" -eq 0 ]
