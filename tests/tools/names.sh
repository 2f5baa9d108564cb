#!/bin/sh
# Numbers and names: strict decimal numbers with the reason for a refusal,
# standard input named as such, an empty scene refused, generator
# expressions named in their errors, materials and names vtrace could not
# read back refused by the generators.
. "$TOP/tests/tools/lib.sh"
dir=$tmp
cd "$dir" || exit 2
# bad WANT cmd...: exit 1, WANT in the message, nothing on stdout
bad() {
	want=$1; shift
	"$@" > out 2> err; st=$?
	[ $st -eq 1 ] || fail "$*: exit $st"
	grep -qF -- "$want" err || fail "$*: '$(cat err)' lacks '$want'"
	[ ! -s out ] || fail "$*: wrote output"
}

# strict numbers: no hexadecimal, no blanks, the reason named
bad "-s: '0x1p-2' is not a number" glossmeter -s 0x1p-2
bad "-s: ' 0.5' is not a number" glossmeter -s ' 0.5'
bad "-exposure: '1e-400' is too small (underflows)" vtrace -exposure 1e-400 -o x.hdr
bad "-exposure: '1e400' is too large (overflows)" vtrace -exposure 1e400 -o x.hdr
printf 'void plastic m 0 0 5 1e-400 1 1 0 0\n' > u.rad
bad "u.rad:1: real argument 1 of 'm': '1e-400' is too small (underflows)" \
	vtrace -x 4 -y 4 -o u.hdr u.rad
printf 'void plastic m 0 0 5 0x32 1 1 0 0\n' > h.rad
bad "h.rad:1: real argument 1 of 'm': '0x32' is not a number" \
	vtrace -x 4 -y 4 -o h.hdr h.rad

printf 'sample,illum,aspecular,L,a,b\nsyn,45,15,0x32,1,1\n' > x.csv
bad "x.csv:2: L*: '0x32' is not a number" flopfit x.csv

# standard input is named; an empty scene is an error, not a black picture
bad "vtrace: standard input: the scene has no surfaces" vtrace < /dev/null
printf 'void plastik m 0 0 0\n' > p.rad
bad "vtrace: standard input:1: " vtrace < p.rad
printf 'void plastic m 0 0 5 1 1 1 0 0\n' > m.rad
bad "vtrace: m.rad: the scene has no surfaces" vtrace -o e.hdr m.rad

# generators: the failing expression named, wherever the error is
bad "psurf: z(s,t) expression:1: z(s,t) expression at s = 0, t = 0: compute error" \
	psurf m p 's' 't' 'sqrt(-1-s)' 2 2
printf 'w(s) = log(s);\n' > w.cal
bad "w.cal:1: y(s,t) expression at s = 0, t = 0: compute error" \
	psurf m p 's' 'w(s)' 't' 2 2 -f w.cal
bad "w.cal:1: r(t) expression at t = 0: compute error" \
	revolve m v 't' 'w(t)' 2 -f w.cal

# a material or name vtrace would not read back is refused
bad "material identifier 'a b' contains whitespace" revolve 'a b' v 't' '1' 2
bad "revolve: identifier 'v" revolve m 'v
w' 't' '1' 2
bad "psurf: identifier 'p q' contains whitespace" psurf m 'p q' 's' 't' '0' 2 2
bad "material identifier 'x!' contains whitespace, a quote or '!'" psurf 'x!' p 's' 't' '0' 2 2

[ $fails -eq 0 ]
