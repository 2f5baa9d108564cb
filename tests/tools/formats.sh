#!/bin/sh
# glossfit -format gltf|mitsuba|pbrt: each file passes a check that does
# not trust the writer (tests/tools/check: a JSON-schema-style jq program
# for the glTF material, the npm gltf-validator when present; xmllint and
# Mitsuba 3's documented plugin parameters; a checker of pbrt-v4's
# syntax), and reads back through glossmeter at the fitted target.  Run
# with the tools on PATH and TOP the repository root.
. "$TOP/tests/tools/lib.sh"
value() { awk -F '\t' -v id="$2" '$1 == id { print $3 }' "$1"; }
check=$TOP/tests/tools/check
cd "$tmp" || exit 1
command -v jq >/dev/null 2>&1 || { echo "FAIL: jq missing (make deps installs it)"; exit 1; }

# gloss 60 at 20 degrees in each renderer's own model
for f in gltf mitsuba pbrt; do
	ext=$f; [ $f = mitsuba ] && ext=xml
	glossfit -t d523-20 60 -format $f -o t.$ext >fit.$f 2>err.$f ||
		fail "glossfit -format $f: $(cat err.$f)"
	glossmeter t.$ext -i d523-20 >read.$f 2>err.$f ||
		fail "glossmeter t.$ext: $(cat err.$f)"
	near "$(value read.$f d523-20)" 60 0.005 "$f read back"
done

# glTF: the schema-style check, and the validator when it is installed
out=$(jq -r -f "$check/gltf-material.jq" t.gltf) || fail "jq on t.gltf"
[ -z "$out" ] || fail "t.gltf: $out"
# the checker catches what it should
printf '{"asset":{"version":"2.0"},"materials":[{"pbrMetallicRoughness":{"roughnessFactor":2}}]}' >bad.gltf
jq -r -f "$check/gltf-material.jq" bad.gltf | grep -q roughnessFactor ||
	fail "the glTF check passes a roughness of 2"
if command -v node >/dev/null 2>&1 && node -e "require('gltf-validator')" 2>/dev/null; then
	node -e "
		const v = require('gltf-validator'), fs = require('fs');
		v.validateBytes(new Uint8Array(fs.readFileSync('t.gltf'))).then((r) => {
			if (r.issues.numErrors > 0) { console.log(JSON.stringify(r.issues.messages)); process.exit(1); }
		}, (e) => { console.log(String(e)); process.exit(1); });" ||
		fail "gltf-validator rejects t.gltf"
else
	echo "formats.sh: the npm gltf-validator is not installed: only the schema-style check of the glTF material ran"
fi

# Mitsuba: well-formed, documented names only
"$check/mitsuba-check" t.xml >mcheck || fail "t.xml: $(cat mcheck)"
sed 's/name="alpha"/name="roughness"/' t.xml >bad.xml
"$check/mitsuba-check" bad.xml >/dev/null && fail "the Mitsuba check passes a parameter roughness"

# pbrt: the syntax and coateddiffuse's parameters
"$check/pbrt-check" t.pbrt >pcheck || fail "t.pbrt: $(cat pcheck)"
sed 's/"float eta"/"float ior"/' t.pbrt >bad.pbrt
"$check/pbrt-check" bad.pbrt >/dev/null && fail "the pbrt check passes a parameter ior"
grep -q '"bool remaproughness" false' t.pbrt || fail "t.pbrt: remaproughness not false"

# a gloss and haze pair (Figure 8) fits the renderers' second quantity
glossfit -d 0.05 0.05 0.05 -t d523-20 100 -t e430-20 60 -hsum -format gltf \
	-o h.gltf >/dev/null 2>err || fail "glossfit haze gltf: $(cat err)"
glossmeter h.gltf -hsum -i d523-20,e430-20 >h.tsv || fail "glossmeter h.gltf"
near "$(value h.tsv d523-20)" 100 0.005 "haze tile G20 read back"
near "$(value h.tsv e430-20)" 60 0.005 "haze tile H20 read back"

# a metal: glTF metallic 1, Mitsuba roughconductor
glossfit -metal -d 0.9 0.6 0.3 -t d523-60 80 -format gltf -o m.gltf >/dev/null 2>err ||
	fail "glossfit -metal gltf: $(cat err)"
grep -q '"metallicFactor": 1' m.gltf || fail "m.gltf: not metallic"
glossmeter m.gltf -i d523-60 >m.tsv && near "$(value m.tsv d523-60)" 80 0.005 "metal gltf read back"
glossfit -metal -d 0.9 0.6 0.3 -t d523-60 80 -format mitsuba -o m.xml >/dev/null 2>err ||
	fail "glossfit -metal mitsuba: $(cat err)"
"$check/mitsuba-check" m.xml >mcheck || fail "m.xml: $(cat mcheck)"
glossmeter m.xml -i d523-60 >m.tsv && near "$(value m.tsv d523-60)" 80 0.005 "metal xml read back"

# refusals: a model the format does not write, a format that is none
refused glossfit "writes the models" -m ward-gmd -t d523-20 60 -format gltf -o x.gltf
refused glossfit "-format: unknown value 'obj'" -t d523-20 60 -format obj -o x.obj
[ -e x.gltf ] && fail "a refused run left x.gltf"

echo "formats.sh: $fails fails"
[ "$fails" -eq 0 ]
