#!/bin/sh
# revolve: the primitives genrev's rules give for profiles worked out by
# hand, radii against awk's sine, moved output, and bad input refused with
# nothing written.
. "$TOP/tests/tools/lib.sh"
cd "$tmp" || exit 2

# a closed can: base (r 0 -> 1 at z 0), wall (z 0 -> 1 at r 1), lid
# (r 1 -> 0 at z 1); every normal out of the solid
revolve m can 'if(t - .5, 1, 0)' 'if(t - .1, if(.9 - t, 1, 0), 0)' 3 > can.rad ||
	fail "can"
flat can.rad > got
cat > want <<'END'
m ring can.1 0 0 0 0 0 -1 0 1
m cylinder can.2 0 0 0 0 0 1 1
m ring can.3 0 0 1 0 0 1 0 1
END
cmp -s got want || { fail "can:"; cat got; }
head -1 can.rad | grep -q "^# revolve m can 'if(t - .5, 1, 0)'" ||
	fail "header line: $(head -1 can.rad)"

# the same can traced the other way round: normals into the solid
revolve m in 'if(t - .5, 0, 1)' 'if(t - .1, if(.9 - t, 1, 0), 0)' 3 -translate 1 2 3 > in.rad ||
	fail "inward can"
flat in.rad > got
cat > want <<'END'
m ring in.1 1 2 4 0 0 -1 0 1
m tube in.2 1 2 4 1 2 3 1
m ring in.3 1 2 3 0 0 1 0 1
END
cmp -s got want || { fail "inward can, moved:"; cat got; }

# a half circle from the bottom up: cones only, radii sin(pi i / 8)
revolve w ball '-cos(PI*t)' 'sin(PI*t)' 8 > ball.rad || fail "ball"
[ "$(grep -c '^w cone ball' ball.rad)" -eq 8 ] || fail "ball: not 8 cones"
flat ball.rad | awk 'BEGIN { pi = atan2(0, -1) }
	{ i = substr($3, 6) + 0
	  if ($4 != 0 || $5 != 0 || $7 != 0 || $8 != 0) bad = 1
	  e = 1e-20
	  if (($6 + cos(pi * (i - 1) / 8)) ^ 2 > e || ($9 + cos(pi * i / 8)) ^ 2 > e ||
	      ($10 - sin(pi * (i - 1) / 8)) ^ 2 > e || ($11 - sin(pi * i / 8)) ^ 2 > e)
		bad = 1 }
	END { exit bad }' || fail "ball: cone ends differ from the circle"
# from the top down it is all cups
revolve w top 'cos(PI*t)' 'sin(PI*t)' 8 | grep -c '^w cup top' | grep -q '^8$' ||
	fail "top-down ball is not 8 cups"

# -f and -e definitions, later ones replacing earlier; RAYPATH lookup
mkdir lib
echo 'H : 2; zz(t) = H*t;' > lib/prof.cal
RAYPATH=lib revolve m c 'zz(t)' '1' 1 -f prof.cal -e 'H : 3;' > c.rad ||
	fail "-f through RAYPATH"
flat c.rad | grep -q '^m cylinder c.1 0 0 0 0 0 3 1$' ||
	fail "-e after -f: $(flat c.rad)"

# the output is a scene vtrace reads
printf 'void plastic m 0 0 5 .5 .5 .5 0 0\nvoid light l 0 0 3 9 9 9\nl sphere s 0 0 4 3 -3 3 .5\n' > lit.rad
vtrace -vp 0 -5 .5 -x 8 -y 8 -o can.hdr lit.rad can.rad || fail "vtrace can"

# bad input: one message, exit 1, nothing on the standard output
bad() { refused revolve "$@"; }   # message fragment, arguments...
bad "is negative at t = 0.75" m x 't' '1 - 2*t' 4
bad "nseg" m x 't' 't' 0
bad "nseg" m x 't' 't' 2x
bad "undefined" m x 'zz(t)' 't' 4
bad "z(t) expression" m x 't +' 't' 4
bad "unknown option -q" m x 't' 't' 4 -q
bad "-translate needs 3 numbers, got 2" m x 't' 't' 4 -translate 1 2
bad "at t = 0" m x 'sqrt(t - .5)' 't' 4
revolve m x 't' 't' 4 -f nope.cal > out 2> err
[ $? -eq 2 ] && [ ! -s out ] && grep -q "nope.cal" err ||
	fail "missing -f file: $(cat err)"
revolve m x 't' > out 2> err
[ $? -eq 1 ] && grep -q "5 operands expected (material name 'z(t)' 'r(t)' nseg), got 3" err ||
	fail "too few arguments: $(cat err)"
revolve m x 't' 't' 2 -translate 1 2 3 -smooth | sed 1d > new.rad &&
	revolve m x 't' 't' 2 -t 1 2 3 -s 2> err | sed 1d > old.rad &&
	cmp -s new.rad old.rad && grep -q "^revolve: -s is an old name: use -smooth$" err ||
	fail "old -t -s"
help_lists revolve -e -f -translate -smooth

# a constant redefined by -e: a warning with both places, as in Radiance;
# the later value is the one used
printf 'R : 1;\n' > r1.cal
revolve m v 't' 'R' 1 -f r1.cal -e 'R : 2;' > red.rad 2> err ||
	fail "redefined constant: $(cat err)"
grep -q "^revolve: -e expression:1: warning: constant 'R' redefined (was defined at .*r1.cal:1)$" err ||
	fail "redefined constant warning: $(cat err)"
grep -q '^	2$' red.rad || fail "redefined constant: the radius is not 2"

[ $fails -eq 0 ]
