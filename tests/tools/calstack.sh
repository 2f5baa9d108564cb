#!/bin/sh
# .cal limits in the tools: the exponential recursion f(40) is refused by
# the work budget, located at its definition, long before a runaway would
# end (the bound below is wall time under sanitizers and load, where a plain
# build takes well under a second of CPU); a .cal as deep
# as the frame budget allows runs in vtrace, revolve and psurf with a 1 MB
# stack (ulimit -s 1024), because they evaluate in threads whose stacks
# hold the evaluator's bound.
. "$TOP/tests/tools/lib.sh"
dir=$tmp
cd "$dir" || exit 2
now() { date +%s; }

# f(n) nests 62 levels per call: f(150) is about 9,400 of the 10,000 frames
awk 'BEGIN { s = "f(n) = if(n, "; for (i = 0; i < 60; i++) s = s "(0+"
	s = s "f(n - 1)"; for (i = 0; i < 60; i++) s = s ")"; print s ", 1);"
	print "deep = f(150);" }' > deep.cal
printf '\n\ng(n) = if(n, g(n - 1) + g(n - 1), 1);\nbig = g(40);\n' > exp.cal
for f in deep exp; do
	cat > $f.rad <<END
void plasfunc paint 2 brdf $f.cal 0 5 .5 .5 .5 .04 .05
paint sphere ball 0 0 4 0 0 0 1
void light bulb 0 0 3 100 100 100
bulb sphere lamp 0 0 4 3 -3 3 .3
END
	echo "brdf(lx, ly, lz) = 1e-3 * $([ $f = deep ] && echo deep || echo big);" >> $f.cal
done
view="-vp 0 -4 0 -vd 0 1 0 -vh 40 -vv 40"

(
	ulimit -s 1024 || exit 0
	vtrace $view -x 8 -y 8 -threads 2 -o deep.hdr deep.rad 2> v.err ||
		echo "FAIL: vtrace: deep .cal with a 1 MB stack: $(cat v.err)"
	revolve m v 't' '1 + 1e-9 * deep' 2 -f deep.cal > deep1.rad 2> r.err ||
		echo "FAIL: revolve: deep .cal with a 1 MB stack: $(cat r.err)"
	psurf m p 's' 't' '1e-9 * deep' 2 2 -f deep.cal > deep2.rad 2> p.err ||
		echo "FAIL: psurf: deep .cal with a 1 MB stack: $(cat p.err)"
) > sub.out 2>&1
if grep -q FAIL sub.out; then fails=$((fails + 1)); cat sub.out; fi
[ -s deep.hdr ] || fail "vtrace wrote no picture of the deep .cal"
grep -q '^m cylinder v.1' deep1.rad || fail "revolve: no wall from deep .cal"

# the exponential recursion: refused, located at g's definition, quickly
t0=$(now)
revolve m v 't' 'big' 2 -f exp.cal > out.rad 2> err; st=$?
[ $st -eq 1 ] || fail "revolve f(40): exit $st"
grep -q "exp.cal:3: .*evaluation budget exceeded in 'g'" err ||
	fail "revolve f(40): $(cat err)"
psurf m p 's' 't' 'big' 2 2 -f exp.cal > out.rad 2> err; st=$?
[ $st -eq 1 ] || fail "psurf f(40): exit $st"
grep -q "exp.cal:3: .*evaluation budget exceeded in 'g'" err ||
	fail "psurf f(40): $(cat err)"
t1=$(now)
[ $((t1 - t0)) -lt 30 ] || fail "revolve and psurf took $((t1 - t0)) s"

# vtrace: a failing function material is an error with its location and
# no picture, a budget hit as much as infinite recursion or a chain
# deeper than the call limit; -keep-going makes the picture and says how
# many pixels were affected
printf 'loop(x) = loop(x);\nchain(n) = if(n, 1 + chain(n - 1), 0);\n' > more.cal
printf 'brdf2(lx, ly, lz) = loop(lx);\nbrdf3(lx, ly, lz) = chain(5000);\n' >> more.cal
sed 's/brdf exp.cal/brdf2 more.cal/' exp.rad > loop.rad
sed 's/brdf exp.cal/brdf3 more.cal/' exp.rad > chain.rad
for f in exp loop chain; do
	case $f in
	exp) want="exp.cal:3: plasfunc 'paint': evaluation budget exceeded in 'g'" ;;
	loop) want="more.cal:1: plasfunc 'paint': recursion too deep in 'loop'" ;;
	chain) want="more.cal:2: plasfunc 'paint': recursion too deep in 'chain'" ;;
	esac
	t0=$(now)
	vtrace $view -x 64 -y 64 -o $f.hdr $f.rad 2> err; st=$?
	t1=$(now)
	[ $st -eq 1 ] || fail "vtrace $f: exit $st"
	grep -q "$want" err || fail "vtrace $f: $(cat err)"
	[ ! -e $f.hdr ] || fail "vtrace $f: wrote a picture"
	[ $((t1 - t0)) -lt 30 ] || fail "vtrace $f: took $((t1 - t0)) s"
	ls -a | grep -q '\.tmp$' && fail "vtrace $f: temporary left"
done
vtrace $view -x 8 -y 8 -keep-going -o kg.hdr loop.rad 2> err ||
	fail "vtrace -keep-going: $(cat err)"
[ -s kg.hdr ] || fail "vtrace -keep-going wrote no picture"
# the ball covers some of the 64 pixels, not all
n=$(sed -n 's/.*-keep-going: \([0-9]*\) of 64 pixels had function errors.*/\1/p' err)
[ "${n:-0}" -gt 0 ] && [ "${n:-0}" -lt 64 ] ||
	fail "vtrace -keep-going: pixel count '$n': $(cat err)"
grep -q "more.cal:1: plasfunc 'paint': recursion too deep" err ||
	fail "vtrace -keep-going: no first error: $(cat err)"

[ $fails -eq 0 ] || { echo "$fails failures"; exit 1; }
