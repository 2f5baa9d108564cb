# lib.sh -- sourced by the tool tests (sh tests/tools/X.sh with the tools on
# PATH and TOP the repository root): a scratch folder $tmp removed at exit,
# fail and its count, and the comparisons several tests make.
set -u
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }

# near ACTUAL EXPECTED TOL WHAT
near() {
	awk -v a="$1" -v b="$2" -v t="$3" 'BEGIN { d = a - b; if (d < 0) d = -d;
		exit !(a != "" && d <= t) }' || fail "$4: got '$1', expected $2 +- $3"
}

# a scene's primitives one a line, "modifier type name reals..."
flat() { awk 'BEGIN { RS = "" } !/^#/ { s = $1 " " $2 " " $3
	for (i = 7; i <= NF; i++) s = s " " $i; print s }' "$1"; }

# help_lists TOOL OPTION...: -h and --help print one list, a usage line
# and each option with a sentence
help_lists() {
	t=$1; shift
	"$t" -h > "$tmp/.help" || fail "$t -h exited $?"
	"$t" --help | cmp -s - "$tmp/.help" || fail "$t --help differs from -h"
	grep -q "^usage: $t " "$tmp/.help" || fail "$t -h: no usage line"
	for o in "$@"; do
		grep -q -- "^  $o .*[A-Za-z]" "$tmp/.help" ||
			fail "$t --help lacks $o with a sentence"
	done
}

# refused TOOL FRAGMENT ARGS...: TOOL ARGS exits 1, writes nothing on the
# standard output and says "TOOL: ...FRAGMENT" (in ./out and ./err)
refused() {
	t=$1 frag=$2; shift 2
	"$t" "$@" > out 2> err
	rc=$?
	[ $rc -eq 1 ] || fail "exit $rc for: $t $*"
	[ -s out ] && fail "output written for: $t $*"
	grep -q "^$t: .*$frag" err || fail "message '$(cat err)' lacks '$frag'"
}
