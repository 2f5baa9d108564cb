#!/bin/sh
# pcompare: errors of hand-made pictures worked out by hand, tolerances
# and exit statuses.
. "$TOP/tests/tools/lib.sh"
cd "$tmp" || exit 2

# 2 x 1 flat RGBE pictures: (128 128 128 129) is 128.5 / 128 in every
# channel, (128 128 128 130) twice that
hdr() {   # file, 8 octal pixel bytes
	{ printf '#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 1 +X 2\n'
	  printf "$2"; } > "$1"
}
hdr a.hdr '\200\200\200\201\200\200\200\201'
hdr b.hdr '\200\200\200\201\200\200\200\202'
hdr c.hdr '\200\200\200\201'

# identical: all zero, exit 0 even with tolerance 0
out=$(pcompare -rmse 0 -max 0 a.hdr a.hdr) || fail "identical pictures: exit $?"
case $out in
*"rel_rmse 0	rel_max 0 at 0 0	rmse 0	max 0	mean_lum 1.004"*) ;;
*) fail "identical: $out" ;;
esac

# b against a: one pixel of three channels differs by v = 1.0039 of 6
# values, rmse = v / sqrt(2); the mean luminance of a is v, so
# rel_rmse = 1 / sqrt(2) = 0.7071 and rel_max = 1 at pixel (1, 0)
out=$(pcompare b.hdr a.hdr) || fail "no tolerance: exit $?"
case $out in
*"rel_rmse 0.707	rel_max 1 at 1 0	rmse 0.7099	max 1.004	mean_lum 1.004"*) ;;
*) fail "b against a: $out" ;;
esac
pcompare -q -rmse 0.71 b.hdr a.hdr > q.out || fail "-rmse 0.71 should pass"
[ -s q.out ] && fail "-q printed for a pass"
pcompare -q -rmse 0.70 b.hdr a.hdr > q.out
[ $? -eq 1 ] || fail "-t 0.70 should fail with 1"
grep -q 'beyond tolerance' q.out || fail "-q says nothing on failure"
pcompare -max 0.99 b.hdr a.hdr > /dev/null
[ $? -eq 1 ] || fail "-m 0.99 should fail with 1"
pcompare -max 1.01 b.hdr a.hdr > /dev/null || fail "-max 1.01 should pass"

# the exposure of an HDR picture is divided out
vtrace_pic() {
	printf 'void light sky 0 0 3 1 2 3\nsky source s 0 0 4 0 1 0 90\n' > s.rad
	vtrace -x 8 -y 8 "$@" s.rad
}
vtrace_pic -o e1.hdr && vtrace_pic -exposure 4 -o e4.hdr || fail "vtrace"
pcompare -rmse 0 e4.hdr e1.hdr > /dev/null || fail "exposure not divided out"
# (1 2 3) is stored as RGBE 64 128 192 130, read back as (64.5 128.5
# 192.5) / 64; its luminance with Rec. 709 weights is 1.8674, with
# Radiance's 1.8078
pcompare -w rec709 e1.hdr e1.hdr | grep -q 'mean_lum 1.867	*$' ||
	fail "-w rec709 mean luminance"
pcompare e1.hdr e1.hdr | grep -q 'mean_lum 1.808	*$' ||
	fail "radiance mean luminance"

# bad input
pcompare c.hdr a.hdr > /dev/null 2> err
[ $? -eq 1 ] && grep -q '^pcompare: ' err || fail "size mismatch: $(cat err)"
pcompare a.hdr missing.hdr > /dev/null 2> err
[ $? -eq 2 ] && grep -q "missing.hdr" err || fail "missing file: $(cat err)"
printf 'not a picture\n' > junk.hdr
pcompare junk.hdr a.hdr > /dev/null 2> err
[ $? -eq 1 ] || fail "junk picture accepted: $(cat err)"
pcompare -rmse x a.hdr a.hdr > /dev/null 2> err
[ $? -eq 1 ] || fail "bad -t accepted"
pcompare a.hdr > /dev/null 2> err
[ $? -eq 1 ] || fail "one picture accepted"
grep -q "2 operands expected (picture reference), got 1" err ||
	fail "operand message: $(cat err)"
pcompare a.hdr b.hdr -q -rmse 1 || fail "options after the pictures"
pcompare -t 0 a.hdr a.hdr > /dev/null 2> err &&
	grep -q "^pcompare: -t is an old name: use -rmse$" err || fail "old -t"
help_lists pcompare -rmse -max -w -q

# a 44-byte PNG declaring a 0x7fff0000-byte tEXt chunk: refused at once,
# in little memory (libpng would allocate the declared length)
printf '\211PNG\r\n\032\n\000\000\000\rIHDR\000\000\000\001\000\000\000\001' > big.png
printf '\010\002\000\000\000\220wS\336\177\377\000\000tEXtabc' >> big.png
[ "$(wc -c < big.png)" -eq 44 ] || fail "big.png is not 44 bytes"
t0=$(date +%s)
if [ -x /usr/bin/time ]; then
	/usr/bin/time -f '%M' -o mem pcompare big.png big.png > /dev/null 2> err
	st=$?
	kb=$(tail -1 mem)
	[ "$kb" -lt 51200 ] || fail "44-byte PNG: $kb KB"
else
	pcompare big.png big.png > /dev/null 2> err; st=$?
fi
t1=$(date +%s)
[ $st -eq 1 ] || fail "44-byte PNG: exit $st"
# whole seconds of a loaded machine, sanitizers included: the read itself
# is timed in test_image
[ $((t1 - t0)) -le 2 ] || fail "44-byte PNG: $((t1 - t0)) s"
grep -q "big.png: bad PNG: tEXt chunk of 2147418112 bytes is longer than the rest of the file" err ||
	fail "44-byte PNG: $(cat err)"

[ $fails -eq 0 ]
