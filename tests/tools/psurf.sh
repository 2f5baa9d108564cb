#!/bin/sh
# psurf: grid cells worked out by hand, orientation and closure of closed
# surfaces by the divergence theorem (computed here in awk from the
# polygons), bad input refused with nothing written, and the form of -s
# output (its numbers are checked in tests/unit/test_smooth.c).
. "$TOP/tests/tools/lib.sh"
cd "$tmp" || exit 2
# Of a polygon file: count, the sum of the vector areas (0 for a closed
# surface), and the enclosed volume sum(centroid . area vector) / 3 (> 0
# when the normals point out)
solid() { awk 'BEGIN { RS = "" } !/^#/ {
	n = (NF - 6) / 3; cx = cy = cz = ax = ay = az = 0
	for (k = 0; k < n; k++) {
		i = 7 + 3 * k; j = 7 + 3 * ((k + 1) % n)
		ax += ($(i+1) - $(j+1)) * ($(i+2) + $(j+2)) / 2
		ay += ($(i+2) - $(j+2)) * ($i + $j) / 2
		az += ($i - $j) * ($(i+1) + $(j+1)) / 2
		cx += $i / n; cy += $(i+1) / n; cz += $(i+2) / n
	}
	np++; sx += ax; sy += ay; sz += az; vol += (cx*ax + cy*ay + cz*az) / 3
	} END { printf "%d %.3g %.15g\n", np, sqrt(sx*sx + sy*sy + sz*sz), vol }' "$1"; }

# a unit square in 2 x 2 cells, counter-clockwise seen from +z
psurf g sq 's' 't' '0' 2 2 > sq.rad || fail "square"
flat sq.rad > got
cat > want <<'END'
g polygon sq.1 0 0 0 0.5 0 0 0.5 0.5 0 0 0.5 0
g polygon sq.2 0 0.5 0 0.5 0.5 0 0.5 1 0 0 1 0
g polygon sq.3 0.5 0 0 1 0 0 1 0.5 0 0.5 0.5 0
g polygon sq.4 0.5 0.5 0 1 0.5 0 1 1 0 0.5 1 0
END
cmp -s got want || { fail "square:"; cat got; }
head -1 sq.rad | grep -q '^# psurf g sq s t 0 2 2$' || fail "header: $(head -1 sq.rad)"

# a saddle cell is not planar: two triangles on the shorter diagonal,
# (1,0)-(0,1) of length sqrt 2 (the other is sqrt 3)
psurf g sd 's' 't' 's*t' 1 1 -translate 0 0 1 > sd.rad || fail "saddle"
flat sd.rad > got
cat > want <<'END'
g polygon sd.1 0 0 1 1 0 1 0 1 1
g polygon sd.2 1 0 1 1 1 2 0 1 1
END
cmp -s got want || { fail "saddle:"; cat got; }

# a sphere of radius 1: 8 x 4 cells, the 16 at the poles triangles, the
# 16 between them planar trapezoids; closed, outward, and its volume
# that of the inscribed polyhedron: 8 sin(pi/4) / 3 (equator slabs) +
# ... computed here from the vertices, so only bounds: below 4 pi / 3,
# above 2/3 of it
psurf r b 'cos(2*PI*s)*sin(PI*t)' 'sin(2*PI*s)*sin(PI*t)' '-cos(PI*t)' 8 4 > b.rad ||
	fail "sphere"
[ "$(flat b.rad | awk 'NF == 12' | wc -l)" -eq 16 ] || fail "sphere: not 16 triangles"
[ "$(flat b.rad | awk 'NF == 15' | wc -l)" -eq 16 ] || fail "sphere: not 16 quads"
solid b.rad | awk '{ v = 4 * atan2(0, -1) / 3
	exit !($1 == 32 && $2 < 1e-9 && $3 < v && $3 > 2 * v / 3) }' ||
	fail "sphere not closed and outward: $(solid b.rad)"
# the octahedron is exact: at 4 x 2 cells the sphere's grid is one, of
# volume 4/3
psurf r o 'cos(2*PI*s)*sin(PI*t)' 'sin(2*PI*s)*sin(PI*t)' '-cos(PI*t)' 4 2 > o.rad
solid o.rad | awk '{ exit !($1 == 8 && ($3 - 4/3)^2 < 1e-24) }' ||
	fail "octahedron: $(solid o.rad)"

# the car shell of the scenes: closed and outward
RAYPATH="$TOP/cal" psurf p body 'shx(s,t)' 'shy(s,t)' 'shz(s,t)' 32 16 -f shell.cal > car.rad ||
	fail "shell"
solid car.rad | awk '{ exit !($2 < 1e-9 && $3 > 1) }' ||
	fail "shell not closed and outward: $(solid car.rad)"
printf 'void plastic p 0 0 5 .5 .5 .5 0 0\nvoid light l 0 0 3 9 9 9\nl sphere s 0 0 4 3 -3 3 .5\n' > lit.rad
vtrace -vp 6 -6 2 -vd -1 1 -.2 -x 8 -y 8 -o car.hdr lit.rad car.rad ||
	fail "vtrace reads the shell"

# -s: the 8 x 4 sphere as 16 pole triangles and 16 quads split in two,
# each a texfunc (smooth.cal, 17 reals) followed by the triangle it
# modifies; nothing else
psurf r b 'cos(2*PI*s)*sin(PI*t)' 'sin(2*PI*s)*sin(PI*t)' '-cos(PI*t)' 8 4 -smooth > bs.rad ||
	fail "sphere -s"
awk 'BEGIN { RS = "" } !/^#/ { $1 = $1; print }' bs.rad | awk '
	NR % 2 == 1 { if ($1 != "r" || $2 != "texfunc" || $3 != "b.t" (NR + 1) / 2 ||
		$4 != 4 || $5 " " $6 " " $7 " " $8 != "sm_dx sm_dy sm_dz smooth.cal" ||
		$9 != 0 || $10 != 17 || NF != 27) bad++; next }
	{ if ($1 != "b.t" NR / 2 || $2 != "polygon" || $3 != "b." NR / 2 ||
		$4 != 0 || $5 != 0 || $6 != 9 || NF != 15) bad++ }
	END { exit !(NR == 96 && bad == 0) }' || { fail "sphere -s form:"; sed -n 1,20p bs.rad; }
# the triangles close the same solid outward
awk 'BEGIN { RS = ""; ORS = "\n\n" } / polygon /' bs.rad > bs_poly.rad
solid bs_poly.rad | awk '{ exit !($1 == 48 && $2 < 1e-9 && $3 > 0) }' ||
	fail "sphere -s not closed and outward: $(solid bs_poly.rad)"
# without -s no texfunc; -s is taken anywhere among the options, the rest
# the same
grep -q texfunc b.rad sq.rad sd.rad && fail "texfunc without -s"
k=0
for opts in "-smooth -e 'R : 1;' -translate 1 2 3" "-e 'R : 1;' -smooth -translate 1 2 3" "-e 'R : 1;' -translate 1 2 3 -smooth"; do
	k=$((k + 1))
	eval "psurf r b 'R*cos(2*PI*s)*sin(PI*t)' 'R*sin(2*PI*s)*sin(PI*t)' '-R*cos(PI*t)' 6 3 $opts" > o.rad ||
		fail "-s in: $opts"
	sed 1d o.rad > o$k.rad
done
grep -q texfunc o1.rad && cmp -s o1.rad o2.rad && cmp -s o1.rad o3.rad ||
	fail "-s at different places gives different output"

# rendered by vtrace, the smoothed ball is much closer to the true sphere
# than the faceted one (a view inside the outline, so only shading
# counts): RMS relative errors measured 0.19 faceted, 0.018 smoothed
ball="'cos(2*PI*s)*sin(PI*t)' 'sin(2*PI*s)*sin(PI*t)' '-cos(PI*t)' 16 8"
eval "psurf red ball $ball" > facet.rad && eval "psurf red ball $ball -smooth" > smooth.rad ||
	fail "ball"
echo 'red sphere ball 0 0 4 0 0 0 1' > exact.rad
printf 'void plastic red 0 0 5 .6 .2 .1 0 0\nvoid light l 0 0 3 300 300 300\nl sphere lamp 0 0 4 4 -6 5 .5\n' > ml.rad
for f in exact facet smooth; do
	RAYPATH="$TOP/cal" vtrace -vp 0 -5 0 -vd 0 1 0 -vh 14 -vv 14 -x 48 -y 48 \
		-o $f.hdr ml.rad $f.rad || fail "vtrace $f"
done
ef=$(pcompare facet.hdr exact.hdr | awk '{ print $3 }')
es=$(pcompare smooth.hdr exact.hdr | awk '{ print $3 }')
awk -v f="$ef" -v s="$es" 'BEGIN { exit !(f > .1 && s < .03 && s < f / 5) }' ||
	fail "smoothed ball: rel_rmse $es, faceted $ef"

bad() { refused psurf "$@"; }   # message fragment, arguments...
bad "at s = 0.75, t = 0" m x 's' 't' 'sqrt(.5 - s)' 4 2
bad "at s = 0.75, t = 0" m x 's' 't' 'sqrt(.5 - s)' 4 2 -smooth
bad "y(s,t) expression" m x 's' ')' 't' 2 2
bad "undefined" m x 's' 't' 'f(s)' 2 2
bad "m" m x 's' 't' '0' 0 2
bad "unknown option" m x 's' 't' '0' 2 2 -q
bad "unknown option" m x 's' 't' '0' 2 2 -smooth -q
bad "-translate needs 3 numbers, got 1" m x 's' 't' '0' 2 2 -translate 1 -smooth
psurf m x 's' 't' 2 2 > out 2> err
[ $? -eq 1 ] && grep -q "7 operands expected (material name 'x(s,t)' 'y(s,t)' 'z(s,t)' m n), got 6" err ||
	fail "too few arguments: $(cat err)"
help_lists psurf -e -f -translate -smooth

[ $fails -eq 0 ]
