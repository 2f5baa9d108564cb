#!/bin/sh
# The random glossmeter sweep (scripts/meter-sweep) in a reduced form:
# 200 cases (25 under the sanitizers, which are slower), none over 5 s
# (20 s), none printing nan, every exit status matching its readings.
set -u
case "$BIN" in
*/san/*) n=25 limit=20 ;;
*) n=200 limit=5 ;;
esac
"$TOP/scripts/meter-sweep" "$BIN" "$n" 7 "$limit"
