#!/bin/sh
# Outputs and what is already there: a FIFO is written through and stays a
# FIFO, an existing file keeps its mode, a symbolic link's target is
# replaced, a directory or a read-only file is refused, every output of a
# run lands or none does, and SIGTERM leaves no temporary behind.
. "$TOP/tests/tools/lib.sh"
dir=$tmp
cd "$dir" || exit 2
temps() { ls -a . real 2>/dev/null | grep -c '\.tmp$'; }

cat > s.rad <<'END'
void plastic grey 0 0 5 .6 .5 .4 0 0
grey sphere ball 0 0 4 0 0 0 1
END
v="-vp 0 -4 0 -vd 0 1 0 -x 8 -y 8"

# a FIFO: the picture goes through it, and it is still a FIFO
mkfifo pipe.hdr
cat pipe.hdr > got &
vtrace $v -o pipe.hdr s.rad 2> err || fail "-o FIFO: $(cat err)"
wait
[ -p pipe.hdr ] || fail "-o FIFO: no longer a FIFO"
head -c 2 got | grep -q '#?' || fail "-o FIFO: no picture came through"

# an existing 0600 file stays 0600
: > private.hdr
chmod 600 private.hdr
vtrace $v -o private.hdr s.rad || fail "-o 0600 file"
[ "$(stat -c %a private.hdr)" = 600 ] ||
	fail "0600 became $(stat -c %a private.hdr)"
[ -s private.hdr ] || fail "0600 file not written"

# a symbolic link: the target is replaced, the link stays
mkdir real
echo old > real/t.hdr
ln -s real/t.hdr link.hdr
vtrace $v -o link.hdr s.rad || fail "-o symlink"
[ -L link.hdr ] || fail "symlink replaced by a file"
head -c 2 real/t.hdr | grep -q '#?' || fail "symlink target not written"

# a directory and a read-only file are refused, untouched
mkdir d.hdr
vtrace $v -o d.hdr s.rad 2> err; st=$?
[ $st -eq 2 ] && grep -q "d.hdr': is a directory" err ||
	fail "-o directory: exit $st, $(cat err)"
echo keep > ro.hdr
chmod 444 ro.hdr
vtrace $v -o ro.hdr s.rad 2> err; st=$?
[ $st -eq 2 ] && grep -q "ro.hdr': is not writable (mode 0444)" err ||
	fail "-o read-only: exit $st, $(cat err)"
[ "$(cat ro.hdr)" = keep ] || fail "read-only file changed"

# two -o, the second cannot be written: the first keeps its old content
echo before > first.hdr
vtrace $v -o first.hdr -o nowhere/second.hdr s.rad 2> err; st=$?
[ $st -eq 2 ] || fail "second -o unwritable: exit $st"
[ "$(cat first.hdr)" = before ] || fail "first -o replaced though the second failed"
glossfit -r 0.003 -d 0 0 0 -i d523-20 -o m.rad -regions nowhere/r.tsv \
	> /dev/null 2> err; st=$?
[ $st -eq 2 ] || fail "glossfit -regions unwritable: exit $st, $(cat err)"
[ ! -e m.rad ] || fail "glossfit wrote -o though -regions failed"
[ "$(temps)" -eq 0 ] || fail "temporaries left: $(ls -a)"

# SIGTERM while vtrace writes: the first picture's temporary exists while
# the second -o, a FIFO nobody reads, keeps the run waiting
mkfifo stuck.hdr
vtrace $v -o big.hdr -o stuck.hdr s.rad 2> err &
pid=$!
n=0
while [ "$(temps)" -eq 0 ] && [ $n -lt 100 ]; do sleep 0.1; n=$((n + 1)); done
[ "$(temps)" -eq 1 ] || fail "no temporary while writing"
kill -TERM $pid
wait $pid; st=$?
[ $st -eq 143 ] || fail "SIGTERM: exit $st"
[ "$(temps)" -eq 0 ] || fail "SIGTERM left $(ls -a | grep tmp)"
[ ! -e big.hdr ] || fail "SIGTERM: big.hdr landed"

[ $fails -eq 0 ]
