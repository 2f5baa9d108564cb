#!/bin/sh
# make-exports.sh -- write the export-shaped fixtures of this folder from the
# shipped derived paint data (../paints/derived_multiangle_lab.csv).  Run
# from this folder; the output is committed, this script says how it was made.
set -eu
src=../paints/derived_multiangle_lab.csv
paints="silver-metallic-paint gold-metallic-paint pearl-paint"

# The 45-degree readings of the chosen paints: name angle L a b
sel() {
	awk -F , -v list="$paints" 'BEGIN { n = split(list, p, " ");
		for (i = 1; i <= n; i++) want[p[i]] = i }
	$1 in want { print $1, $3, $4, $5, $6 }' "$src"
}

# The 15-degree set (-45 -30 -15 15 45 80) is not in the data: each value is
# the 45-degree curve of the paint, piecewise linear in ln |gamma| between
# its readings at 15 25 45 75 110, at |gamma|.  It shows the layout, not
# the physics of 15-degree illumination.
ill15() {
	sel | awk '{ k = $1; g = $2; if (g < 0) next;
		n[k]++; G[k, n[k]] = g; L[k, n[k]] = $3; A[k, n[k]] = $4; B[k, n[k]] = $5
		if (!(k in seen)) { seen[k] = 1; order[++m] = k } }
	function at(k, x, c,   i, t) {
		for (i = 1; i < n[k] && G[k, i + 1] < x; i++) ;
		t = (log(x) - log(G[k, i])) / (log(G[k, i + 1]) - log(G[k, i]))
		if (c == 1) return L[k, i] + t * (L[k, i + 1] - L[k, i])
		if (c == 2) return A[k, i] + t * (A[k, i + 1] - A[k, i])
		return B[k, i] + t * (B[k, i + 1] - B[k, i]) }
	END { split("-45 -30 -15 15 45 80", as, " ");
		for (j = 1; j <= m; j++) for (i = 1; i <= 6; i++) {
			k = order[j]; x = as[i] < 0 ? -as[i] : as[i]
			printf "%s %d %.2f %.2f %.2f\n", k, as[i], at(k, x, 1), at(k, x, 2),
				at(k, x, 3) } }'
}

# display sRGB of a reading, rounded (a value, not used by any reader)
rgb='function rgb(v) { v = int(v * 2.55); return v < 0 ? 0 : v > 255 ? 255 : v }'

# MA-T12 style: long, decorated headers, r,g,b and Date/Time, both
# illuminations (12 geometries a panel)
{
	echo 'Name,Geometry,L* (D65/10),a* (D65/10),b* (D65/10),r,g,b,Date/Time'
	{ ill15 | sed 's/^/15 /'; sel | sed 's/^/45 /'; } | awk "$rgb"'
		{ printf "%s,%das%d,%.2f,%.2f,%.2f,%d,%d,%d,2026-11-30 14:%02d\n",
			$2, $1, $3, $4, $5, $6, rgb($4), rgb($4 - $5), rgb($4 - $6), NR % 60 }'
} >ma-t12-long.csv

# the instrument's spreadsheet export: 3 preamble lines, then the same
{
	echo 'Multi-angle colour report'
	echo 'Instrument: MA-T12 style,Serial 0000'
	echo 'Exported: 2026-11-30'
	cat ma-t12-long.csv
} >ma-t12-preamble.csv

# BYK-mac style: wide, L*15-style headers, six angles at 45 degrees,
# sparkle and graininess beside them
sel | awk 'BEGIN { split("-15 15 25 45 75 110", as, " ") }
	{ k = $1; if (!(k in seen)) { seen[k] = 1; order[++m] = k }
	  L[k, $2] = $3; A[k, $2] = $4; B[k, $2] = $5 }
	END {
		h = "Sample"
		for (i = 1; i <= 6; i++)
			h = h sprintf(",L*%s,a*%s,b*%s", as[i], as[i], as[i])
		print h ",Sa15,Si15,Sa45,Si45,Sa75,Si75,G"
		for (j = 1; j <= m; j++) {
			k = order[j]; r = k
			for (i = 1; i <= 6; i++)
				r = r sprintf(",%.2f,%.2f,%.2f", L[k, as[i]], A[k, as[i]],
					B[k, as[i]])
			print r ",4.1,3.2,2.2,1.8,1.0,0.9,3.5"
		} }' >byk-wide.csv

# European lab: sep=; first line, BOM, CRLF, ';', decimal commas, trailing
# empty fields, decorated with D65/10 (a* D65/10 form)
{
	printf '\357\273\277sep=;\r\n'
	printf 'Name;Illumination;Aspecular;L* D65/10;a* D65/10;b* D65/10;Comment;;\r\n'
	sel | awk '{ printf "%s;45;%s;%.2f;%.2f;%.2f;;;\r\n", $1, $2, $3, $4, $5 }' |
		sed 's/\([0-9]\)\.\([0-9]\)/\1,\2/g'
} >lab-semicolon.csv

# L*C*h with a header, and the same without one (to be refused unless the
# columns are named)
sel | awk '{ c = sqrt($4 * $4 + $5 * $5); h = atan2($5, $4) * 45 / atan2(1, 1);
	if (h < 0) h += 360
	printf "%s,45as%s,%.2f,%.10f,%.10f\n", $1, $2, $3, c, h }' >lch-noheader.csv
{ echo 'Sample,Geometry,L*,C*ab,hab'; cat lch-noheader.csv; } >lch.csv

# panel names with '#', quotes and blanks
{
	echo 'Sample name,Illumination,Aspecular,L*,a*,b*'
	sel | awk -F ' ' '$1 == "silver-metallic-paint" {
		printf "\"Panel \"\"A\"\" #1, lot 7\",45,%s,%.2f,%.2f,%.2f\n", $2, $3, $4, $5 }
	$1 == "gold-metallic-paint" {
		printf "Panel #2 gold,45,%s,%.2f,%.2f,%.2f\n", $2, $3, $4, $5 }'
} >names.csv
