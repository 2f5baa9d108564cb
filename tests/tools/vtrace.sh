#!/bin/sh
# vtrace: pictures of the right size in every format, thread-count
# independence, and bad input refused with file:line and exit 1.
. "$TOP/tests/tools/lib.sh"
cd "$tmp" || exit 2
# the pixels of an HDR picture: what follows the resolution line
pixels() { tail -c +$(($(grep -a -b -m1 '^-Y' "$1" | cut -d: -f1) + 1)) "$1"; }

cat > s.rad <<'END'
# a ball on a floor under a lamp
void plastic grey 0 0 5 .6 .5 .4 .2 .1
grey polygon floor 0 0 12 -5 -5 0 5 -5 0 5 5 0 -5 5 0
void metal gold 0 0 5 .9 .7 .3 .9 .05
gold sphere ball 0 0 4 0 0 1 1
void light bulb 0 0 3 100 100 100
bulb sphere lamp 0 0 4 2 -3 4 .3
END
view="-vp 0 -6 2 -vd 0 1 -.2 -vh 60 -vv 45"

# HDR to a file and to stdout: the aspect rule gives 40 x 29
vtrace $view -x 40 -y 40 -o a.hdr s.rad || fail "hdr render"
grep -a -q '^-Y 29 +X 40$' a.hdr || fail "hdr resolution"
grep -a -q '^VIEW= -vtv -vp 0 -6 2' a.hdr || fail "hdr VIEW= line"
grep -a -q '^vtrace .*-o a.hdr s.rad$' a.hdr || fail "hdr command line"
vtrace $view -x 40 -y 40 s.rad > b.hdr || fail "hdr to stdout"
pixels a.hdr > pa; pixels b.hdr > pb
cmp -s pa pb || fail "stdout and -o pictures differ"

# PNG: width and height from IHDR; EXR by suffix and by -f
vtrace $view -x 40 -y 40 -exposure 0.5 -o a.png s.rad || fail "png render"
size=$(od -An -tx1 -j16 -N8 a.png | tr -d ' \n')
[ "$size" = "000000280000001d" ] || fail "png size $size (want 40 x 29)"
vtrace $view -x 16 -y 16 -o a.exr s.rad || fail "exr render"
[ "$(head -c 4 a.exr | od -An -tx1 | tr -d ' \n')" = "762f3101" ] ||
	fail "exr magic"
vtrace $view -x 16 -y 16 -format exr -o pic.out s.rad || fail "-format exr"
[ "$(head -c 4 pic.out | od -An -tx1 | tr -d ' \n')" = "762f3101" ] ||
	fail "-f exr did not write OpenEXR"

# the same bytes from 1 and 2 threads, with every kind of ray
vtrace $view -x 48 -y 32 -samples 4 -ab 1 -ad 4 -threads 1 -o n1.hdr s.rad || fail "-threads 1"
vtrace $view -x 48 -y 32 -samples 4 -ab 1 -ad 4 -threads 2 -o n2.hdr s.rad || fail "-threads 2"
# the command lines differ by the -n value; compare the pixels
pixels n1.hdr > p1; pixels n2.hdr > p2
cmp -s p1 p2 || fail "pictures depend on the thread count"

# several -o files hold the same picture: the HDR pixels equal those of
# a render to one file, the PNG bytes those of a PNG render
vtrace $view -x 40 -y 40 -o m.hdr -o m.png -o m.exr s.rad || fail "three -o"
pixels m.hdr > pm; cmp -s pa pm || fail "-o m.hdr -o ... differs from -o a.hdr"
vtrace $view -x 40 -y 40 -o one.png s.rad || fail "png render"
[ "$(head -c 4 m.exr | od -An -tx1 | tr -d ' \n')" = "762f3101" ] ||
	fail "third -o is not OpenEXR"
pcompare -rmse 0 m.png one.png > /dev/null || fail "-o png differs from one PNG"
# -simulate all changes nothing in the picture
vtrace $view -x 40 -y 40 -simulate all -o sim.hdr s.rad || fail "-simulate all"
pixels sim.hdr > psim; cmp -s pa psim || fail "-simulate all changes the picture"
vtrace -simulate some s.rad > /dev/null 2> err; [ $? -eq 1 ] ||
	fail "-simulate some accepted"

# -stats reports rays (8 x 6 pixels) and what was switched off
vtrace $view -x 8 -y 8 -stats -o st.hdr s.rad 2> st.err || fail "-stats"
grep -q 'rays: primary 48,' st.err || fail "-stats primary rays"
grep -q 'ambient rays: off (-ab 0)' st.err || fail "-stats plan"

# every HDR names its primaries; -exposure scales an EXR too (the pixels
# of -exposure 2 are twice those of 1, read back through pcompare's
# reader); -t reports progress off a terminal; rpict's -ps and -dj are
# read, noted and ignored (the same pixels)
grep -a -q '^PRIMARIES= 0.6400 0.3300 0.3000 0.6000 0.1500 0.0600 0.3127 0.3290$' a.hdr ||
	fail "hdr PRIMARIES= line"
vtrace $view -x 16 -y 16 -exposure 2 -format exr -o e2.exr s.rad &&
	vtrace $view -x 16 -y 16 -format exr -o e1.exr s.rad &&
	vtrace $view -x 16 -y 16 -o e1.hdr s.rad || fail "exr exposure renders"
pcompare -rmse 0.01 e1.exr e1.hdr > /dev/null || fail "exr and hdr differ"
pcompare -q -rmse 0.01 e2.exr e1.hdr > /dev/null && fail "-exposure 2 left the exr as it was"
vtrace $view -x 8 -y 8 -t 1e-9 -o t.hdr s.rad 2> t.err || fail "-t"
grep -q '^vtrace: 100% (6 of 6 rows) after [0-9.]* s$' t.err || fail "-t lines: $(cat t.err)"
vtrace $view -x 40 -y 40 -ps 4 -dj .7 -o ps.hdr s.rad 2> ps.err || fail "-ps -dj"
grep -q '^vtrace: -ps 4 ignored: every pixel is traced' ps.err || fail "-ps note"
grep -q '^vtrace: -dj .7 ignored: ' ps.err || fail "-dj note"
pixels ps.hdr > pps; cmp -s pa pps || fail "-ps -dj changed the picture"
# the irradiance cache: on by default with -ab, off with -aa 0; against
# -aa 0 -ad 512, 64 rays a record are nearer than 64 at every point
# (measured: 0.127 and 0.242 relative RMSE)
vtrace $view -x 16 -y 16 -ab 1 -ad 64 -stats -o c1.hdr s.rad 2> c1.err &&
	vtrace $view -x 16 -y 16 -ab 1 -ad 64 -aa 0 -stats -o c0.hdr s.rad 2> c0.err &&
	vtrace $view -x 16 -y 16 -ab 1 -ad 512 -aa 0 -o cr.hdr s.rad ||
	fail "-aa renders"
grep -q 'irradiance cache: [0-9]* records' c1.err || fail "cache stats"
grep -q 'irradiance cache: off (-aa 0)' c0.err || fail "-aa 0 plan line"
pcompare -rmse 0.16 c1.hdr cr.hdr > /dev/null || fail "cache picture far from -ad 512"
pcompare -q -rmse 0.16 c0.hdr cr.hdr > /dev/null && fail "-aa 0 -ad 64 as near as the cache"

# bad input: one message with file:line, exit 1, no picture left behind
check_bad() {   # expected message fragment, scene text
	printf '%s\n' "$2" > bad.rad
	rm -f out.png
	vtrace -x 8 -y 8 -o out.png bad.rad 2> err
	rc=$?
	[ $rc -eq 1 ] || fail "exit $rc for: $2"
	grep -q "^vtrace: bad.rad:[0-9]*: .*$1" err ||
		fail "message '$(cat err)' lacks '$1'"
	[ ! -e out.png ] || fail "partial picture for: $2"
}
check_bad "unknown type 'plastik'" "void plastik m 0 0 5 1 1 1 0 0"
check_bad "undefined modifier 'm'" "m sphere s 0 0 4 0 0 0 1"
check_bad "'nan' is not a number" "void plastic m 0 0 5 1 nan 1 0 0"
check_bad "takes 5 real arguments, not 4" "void plastic m 0 0 4 1 1 1 0"
check_bad "end of input" "void plastic m 0 0 5 1 1"
check_bad "use -allow-commands to permit it" "!echo hello"
check_bad "cannot be a light source" "void light l 0 0 3 1 1 1
l cone c 0 0 8 0 0 0 0 0 1 1 0"
printf 'void plastic m 0 0 5 1 1 1 0 0\n\001\002garbage\n' > bad.rad
vtrace -x 8 -y 8 -o out.png bad.rad 2> err
[ $? -eq 1 ] && grep -q '^vtrace: bad.rad:2: unexpected byte 0x01' err ||
	fail "binary garbage: $(cat err)"

# commands run only when permitted
printf 'void plastic m 0 0 5 1 1 1 0 0\n!echo m sphere s 0 0 4 0 3 0 1\n' > cmd.rad
vtrace -x 8 -y 8 -allow-commands -o cmd.hdr cmd.rad || fail "-allow-commands"

# -i: one radiance a ray.  The smooth tile under a light at cosine 0.142
# against the closed form L omega c C (1 - s_v) (1 - F(c)) / pi (Radiance's
# rtrace reads the same: 8.717948e-04 7.264956e-04 5.811965e-04).
cat > tile.rad <<'END'
void light sun 0 0 3 1000 1000 1000
sun source s 0 0 4 0.989866658 0 0.142 0.5
void plastic tile 0 0 5 .6 .5 .4 .05 0
tile polygon t 0 0 12 -1 -1 0 1 -1 0 1 1 0 -1 1 0
END
printf '# eye above the tile\n0 -0.5 1 0 0.5 -1\n\n0 0 1 0 0 -1\n' > rays
vtrace -rays tile.rad < rays > rays.out || fail "-rays"
[ "$(wc -l < rays.out)" -eq 2 ] || fail "-rays: $(wc -l < rays.out) lines for 2 rays"
awk 'NR == 1 {
	c = 0.142; pi = atan2(0, -1); om = 2 * pi * (1 - cos(0.25 * pi / 180))
	cv = 1 / sqrt(1.25); F = exp(-5.85 * cv) - 0.00287989916
	sv = 0.05 + F * 0.95; Fl = exp(-5.85 * c) - 0.00287989916
	want = 1000 * om * c * 0.6 * (1 - sv) * (1 - Fl) / pi
	d = $1 / want - 1; if (d < 0) d = -d
	exit !(NF == 3 && d < 1e-6) }' rays.out ||
	fail "-rays tile: $(head -n 1 rays.out)"
# bad rays: a located message, exit 1, nothing on standard output
check_bad_ray() {   # expected message fragment, input
	printf '%s\n' "$2" | vtrace -rays tile.rad > bad.out 2> err
	rc=$?
	[ $rc -eq 1 ] || fail "-rays exit $rc for: $2"
	grep -q "^vtrace: standard input:[0-9]*: .*$1" err ||
		fail "-rays message '$(cat err)' lacks '$1'"
	[ ! -s bad.out ] || fail "-rays partial output for: $2"
}
check_bad_ray "5 numbers where a ray needs 6" "0 0 1 0 0 -1
0 0 1 0 0"
check_bad_ray "more than 6 numbers" "0 0 1 0 0 -1 7"
check_bad_ray "dz: 'x' is not a number" "0 0 1 0 0 x"
check_bad_ray "the direction is zero" "0 0 1 0 0 0"
check_bad_ray "oy: 'inf' is not a number" "0 inf 1 0 0 -1"
printf '0 0 1 0 0 -1\n' | vtrace -rays > /dev/null 2> err
[ $? -eq 1 ] && grep -q 'name the scene files' err || fail "-rays without a scene"

# glossfit's anisotropic materials render: plastic2, and metal2 with -metal
glossfit -m ward-gmd -r .05 -ry .2 -o an.rad > /dev/null || fail "glossfit -ry"
glossfit -m ward-gmd -r .05 -ry .2 -metal -n an2 -o an2.rad > /dev/null ||
	fail "glossfit -ry -metal"
grep -q '^void plastic2 material' an.rad || fail "glossfit wrote no plastic2"
grep -q '^void metal2 an2' an2.rad || fail "glossfit wrote no metal2"
printf 'material sphere b 0 0 4 0 0 0 1\nan2 sphere c 0 0 4 2 0 0 1\n%s\n' \
	"void light l 0 0 3 9 9 9" > an-geo.rad
printf 'l sphere lamp 0 0 4 1 -4 3 .2\n' >> an-geo.rad
vtrace -vp 1 -5 1 -vd 0 1 -.2 -x 16 -y 16 -o an.hdr an.rad an2.rad an-geo.rad ||
	fail "glossfit's plastic2 and metal2 do not render"
check_bad "both roughnesses must exceed 1e-6" \
	"void plastic2 m 4 1 0 0 . 0 6 .5 .5 .5 .05 .05 0"

# alias: a scene through aliases is the scene with the originals, pixel
# for pixel
cat > orig.rad <<'END'
void texfunc tilt 4 .2 0 0 . 0 0
tilt plastic red 0 0 5 .7 .3 .2 .05 .05
void light l 0 0 3 9 9 9
l sphere lamp 0 0 4 1 -4 3 .2
END
cp orig.rad al.rad
printf 'red sphere b 0 0 4 0 0 0 1\n' >> orig.rad
printf 'inherit alias red2 red\nvoid alias red3 red2\n' >> al.rad
printf 'tilt alias red4 red3\nred4 sphere b 0 0 4 0 0 0 1\n' >> al.rad
vtrace -vp 1 -5 1 -vd 0 1 -.2 -x 16 -y 16 -o orig.hdr orig.rad || fail "orig"
vtrace -vp 1 -5 1 -vd 0 1 -.2 -x 16 -y 16 -o al.hdr al.rad || fail "alias"
pixels orig.hdr > po; pixels al.hdr > pal
cmp -s po pal || fail "a scene through aliases differs from the originals"
check_bad "surfaces cannot be aliased" "void plastic m 0 0 5 1 1 1 0 0
m sphere s 0 0 4 0 0 0 1
void alias a s"

# rayinit.cal's dot(v1, v2), with the built-in N and D and a vector of a
# function file: the picture of the same bend written out by hand
printf 'up(i) = select(i, 0, 0, 1);\nbend = 0.3*dot(N, D) + 0.1*dot(up, N)\n' \
	> vec.cal
printf 'void texfunc t 4 bend 0 0 vec.cal 0 0\n' > dot.rad
printf 'void texfunc t 4 0.3*(Nx*Dx+Ny*Dy+Nz*Dz)+0.1*Nz 0 0 . 0 0\n' > hand.rad
for f in dot hand; do
	printf 't plastic p 0 0 5 .7 .3 .2 .05 .05\np sphere b 0 0 4 0 0 0 1\n' >> $f.rad
	printf 'void light l 0 0 3 9 9 9\nl sphere lamp 0 0 4 1 -4 3 .2\n' >> $f.rad
	vtrace -vp 1 -5 1 -vd 0 1 -.2 -x 16 -y 16 -o $f.hdr $f.rad ||
		fail "texfunc with dot(v1, v2): $f"
done
pixels dot.hdr > pdot; pixels hand.hdr > phand
cmp -s pdot phand || fail "dot(N, D) differs from the same sum by hand"

# usage errors and missing files
vtrace -x 0 -o u.hdr s.rad 2> err; [ $? -eq 1 ] || fail "-x 0 accepted"
vtrace -bogus s.rad 2> err; [ $? -eq 1 ] || fail "unknown option accepted"
grep -q "unknown option -bogus" err || fail "unknown option message"
vtrace s.rad -x 8 -y 8 -o after.hdr || fail "options after the scene"
vtrace -x 8 -y 8 -s 2 -n 1 -o old.hdr s.rad 2> err &&
	vtrace -x 8 -y 8 -samples 2 -threads 1 -o new.hdr s.rad &&
	pixels old.hdr > pold && pixels new.hdr > pnew && cmp -s pold pnew &&
	grep -q "^vtrace: -s is an old name: use -samples$" err ||
	fail "old -s -n: $(cat err)"
[ -s after.hdr ] || fail "options after the scene: no picture"
vtrace -vp 1 2 -o u.hdr s.rad 2> err
grep -q "vtrace: -vp needs 3 numbers, got 2" err || fail "-vp count message"
vtrace -vtl -o u.hdr s.rad 2> err; [ $? -eq 1 ] || fail "-vtl accepted"
vtrace -o u.hdr missing.rad 2> err; [ $? -eq 2 ] || fail "missing file status"
grep -q "cannot open 'missing.rad'" err || fail "missing file message"
help_lists vtrace -o -format -exposure -x -y -vp -vd -vu -vh -vv -vf -samples \
	-threads -ab -ad -aa -ar -av -st -ls -lr -lw -seed -simulate -allow-commands -stats -t -ps -dj \
	-defaults -rays

[ $fails -eq 0 ] && echo "vtrace: all checks passed"
[ $fails -eq 0 ]
