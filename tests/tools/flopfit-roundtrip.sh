#!/bin/sh
# flopfit round trip: every shipped paint fitted, written as a BRTDfunc,
# rendered by vtrace's ray mode under the readings' own geometry (a distant
# source at the illumination angle, the surface seen at each measured
# aspecular angle), turned back into CIELAB here and compared with the
# readings by CIEDE2000.  It goes only through the written file and the
# renderer: the reflectance factor is the paint's radiance over that of a
# perfect diffuser (plastic, white, no specularity) under the same source,
# the sRGB-to-XYZ matrix and CIEDE2000 (Sharma, Wu and Dalal 2005) are
# computed below, and the CIEDE2000 code is checked on their published
# pairs first.  Also: under indirect light alone a coated paint shows the
# diffuse reals of its material (not black).
#
# usage (make check): sh tests/tools/flopfit-roundtrip.sh with the tools on
# PATH and TOP the root.  ROUNDTRIP_REPORT=1 also prints the figures of
# flopfit(1), "Round trip", for the other settings.
. "$TOP/tests/tools/lib.sh"
paints="$TOP/tests/data/paints/derived_multiangle_lab.csv"
cd "$tmp" || exit 2

# CIEDE2000 of L1 a1 b1 L2 a2 b2 on each line, one value a line
de00() {
	awk 'function atan2d(y, x,   h) { if (x == 0 && y == 0) return 0
		h = atan2(y, x) * 180 / pi; return h < 0 ? h + 360 : h }
	function cosd(d) { return cos(d * pi / 180) }
	function sind(d) { return sin(d * pi / 180) }
	BEGIN { pi = atan2(0, -1) }
	{ L1 = $1; a1 = $2; b1 = $3; L2 = $4; a2 = $5; b2 = $6
	  C1 = sqrt(a1 * a1 + b1 * b1); C2 = sqrt(a2 * a2 + b2 * b2)
	  Cm = (C1 + C2) / 2; G = 0.5 * (1 - sqrt(Cm ^ 7 / (Cm ^ 7 + 25 ^ 7)))
	  ap1 = (1 + G) * a1; ap2 = (1 + G) * a2
	  Cp1 = sqrt(ap1 * ap1 + b1 * b1); Cp2 = sqrt(ap2 * ap2 + b2 * b2)
	  hp1 = atan2d(b1, ap1); hp2 = atan2d(b2, ap2)
	  dL = L2 - L1; dC = Cp2 - Cp1
	  if (Cp1 * Cp2 == 0) dh = 0
	  else { dh = hp2 - hp1; if (dh > 180) dh -= 360; else if (dh < -180) dh += 360 }
	  dH = 2 * sqrt(Cp1 * Cp2) * sind(dh / 2)
	  Lm = (L1 + L2) / 2; Cpm = (Cp1 + Cp2) / 2
	  if (Cp1 * Cp2 == 0) hm = hp1 + hp2
	  else if (hp1 - hp2 > 180 || hp2 - hp1 > 180)
		hm = (hp1 + hp2 < 360) ? (hp1 + hp2 + 360) / 2 : (hp1 + hp2 - 360) / 2
	  else hm = (hp1 + hp2) / 2
	  T = 1 - 0.17 * cosd(hm - 30) + 0.24 * cosd(2 * hm) + 0.32 * cosd(3 * hm + 6) \
		- 0.20 * cosd(4 * hm - 63)
	  dth = 30 * exp(-((hm - 275) / 25) ^ 2)
	  RC = 2 * sqrt(Cpm ^ 7 / (Cpm ^ 7 + 25 ^ 7))
	  SL = 1 + 0.015 * (Lm - 50) ^ 2 / sqrt(20 + (Lm - 50) ^ 2)
	  SC = 1 + 0.045 * Cpm; SH = 1 + 0.015 * Cpm * T
	  RT = -sind(2 * dth) * RC
	  printf "%.6f\n", sqrt((dL / SL) ^ 2 + (dC / SC) ^ 2 + (dH / SH) ^ 2 \
		+ RT * (dC / SC) * (dH / SH)) }'
}

# Sharma, Wu and Dalal's pairs 1, 7, 13, 17, 19, 25, 31, 34 and their
# differences
cat > sharma.txt <<'END'
50.0000 2.6772 -79.7751 50.0000 0.0000 -82.7485 2.0425
50.0000 0.0000 0.0000 50.0000 -1.0000 2.0000 2.3669
50.0000 2.4900 -0.0010 50.0000 -2.4900 0.0011 7.2195
50.0000 2.5000 0.0000 73.0000 25.0000 -18.0000 27.1492
50.0000 2.5000 0.0000 50.0000 3.1736 0.5854 1.0000
60.2574 -34.0099 36.2677 60.4626 -34.1751 39.4387 1.2644
90.8027 -2.0831 1.4410 91.1528 -1.6435 0.0447 1.4441
2.0776 0.0795 -1.1350 0.9033 -0.0636 -0.5514 0.9082
END
de00 < sharma.txt > sharma.out
paste -d' ' sharma.txt sharma.out | while read -r l1 a1 b1 l2 a2 b2 want got; do
	near "$got" "$want" 1e-4 "CIEDE2000 of $l1 $a1 $b1 / $l2 $a2 $b2"
done

# the scene: the paint, a perfect diffuser beside it, a distant source at
# the illumination angle (degrees) on the -x side
scene() {
	awk -v t="$1" 'BEGIN { pi = atan2(0, -1); s = sin(t * pi / 180)
		c = cos(t * pi / 180)
		print "void light sun 0 0 3 1e4 1e4 1e4"
		printf "sun source src 0 0 4 %.15g 0 %.15g 0.5\n", -s, c
		print "paint polygon panel 0 0 12 -50 -50 0 50 -50 0 50 50 0 -50 50 0"
		print "void plastic diffuser 0 0 5 1 1 1 0 0"
		print "diffuser polygon ref 0 0 12 -50 100 0 50 100 0 50 200 0 -50 200 0" }'
}

# rays toward the paint (y = 0) and the diffuser (y = 150) from the
# direction of aspecular angle g: polar angle t - g on the +x side
rays() {
	awk -v t="$1" -v g="$2" 'BEGIN { pi = atan2(0, -1); a = (t - g) * pi / 180
		x = sin(a); z = cos(a)
		printf "%.15g 0 %.15g %.15g 0 %.15g\n", 10 * x, 10 * z, -x, -z
		printf "%.15g 150 %.15g %.15g 0 %.15g\n", 10 * x, 10 * z, -x, -z }'
}

# linear sRGB reflectance factors to CIELAB, D65/2 white (the matrix of
# IEC 61966-2-1, whose rows sum to the white)
rgb2lab() {
	awk 'function f(t) {
		if (t > 216 / 24389) return t ^ (1 / 3)
		return (24389 / 27 * t + 16) / 116 }
	{ X = 0.4123908 * $1 + 0.3575843 * $2 + 0.1804808 * $3
	  Y = 0.2126390 * $1 + 0.7151687 * $2 + 0.0721923 * $3
	  Z = 0.0193308 * $1 + 0.1191948 * $2 + 0.9505322 * $3
	  fx = f(X / 0.9504559); fy = f(Y); fz = f(Z / 1.0890577)
	  printf "%.6f %.6f %.6f\n", 116 * fy - 16, 500 * (fx - fy), 200 * (fy - fz) }'
}

# roundtrip TAG FLOPFIT-OPTIONS...: rt-TAG.txt with a line
# "sample aspecular dE00 L a b (rendered)" per positive measured angle of
# every sample, and rt-TAG.neg for the negative ones
roundtrip() {
	tag=$1; shift
	: > "rt-$tag.txt"; : > "rt-$tag.neg"
	awk -F, '!/^#/ && $1 != "sample" { print $1 }' "$paints" | sort -u |
	while read -r s; do
		flopfit "$@" -select "$s" -M paint -o "p-$tag.rad" "$paints" 2> fit.err ||
			{ fail "$tag: flopfit -select $s"; cat fit.err; continue; }
		awk -F, -v s="$s" '$1 == s { print $2, $3, $4, $5, $6 }' "$paints" \
			> readings.txt
		# one render for each illumination angle, of all its readings
		for t in $(awk '{ print $1 }' readings.txt | sort -u); do
			awk -v t="$t" '$1 == t' readings.txt > at.txt
			scene "$t" > scene.rad
			while read -r t g L a b; do rays "$t" "$g"; done < at.txt |
				RAYPATH=".:$TOP/cal" vtrace -rays -ab 0 -av 0 0 0 \
				"p-$tag.rad" scene.rad > out.txt 2> vt.err ||
				{ fail "$tag: vtrace $s at $t"; cat vt.err; continue; }
			# reflectance factor: paint over perfect diffuser
			awk 'NR % 2 == 1 { r = $1; g = $2; b = $3 }
				NR % 2 == 0 { printf "%.9g %.9g %.9g\n", r / $1, g / $2, b / $3 }' \
				out.txt | rgb2lab > lab.txt
			awk '{ print $3, $4, $5 }' at.txt | paste -d' ' - lab.txt | de00 \
				> de.txt
			paste -d' ' at.txt de.txt lab.txt | while read -r t g L a b d l2 a2 b2
			do
				case $g in
				-*) echo "$s $g $d $l2 $a2 $b2" >> "rt-$tag.neg" ;;
				*) echo "$s $g $d $l2 $a2 $b2" >> "rt-$tag.txt" ;;
				esac
			done
		done
	done
}

# worst TAG: "max mean n" of rt-TAG.txt's differences
worst() {
	awk '{ if ($3 > m) m = $3; s += $3; n++ }
		END { printf "%.4f %.4f %d\n", m, n ? s / n : 0, n }' "rt-$1.txt"
}

# the promise: the defaults with -norm white and a mirror coat
roundtrip mirror -norm white -C mirror
set -- $(worst mirror)
[ "$3" -eq 85 ] || fail "mirror: $3 angles compared (want 17 samples x 5)"
near "$1" 0 0.5 "mirror coat, -norm white: largest CIEDE2000 over every angle"
awk '$3 > 0.5 { print "  " $0 }' rt-mirror.txt

# under indirect light alone (-av, no source, the mirror ray escaping) the
# coated paint shows its front diffuse reals, not black
flopfit -C mirror -select gold-metallic-paint -M paint -o gold.rad "$paints" 2>/dev/null ||
	fail "flopfit gold"
d=$(awk '$1 ~ /^[0-9]+$/ && $2 ~ /^[0-9.eE+-]+$/ && NF >= 4 && !done { print $2, $3, $4; done = 1 }' gold.rad)
echo "paint polygon panel 0 0 12 -1 -1 0 1 -1 0 1 1 0 -1 1 0" > panel.rad
echo "0 0 1 0 0 -1" | RAYPATH=".:$TOP/cal" vtrace -rays -ab 0 -av 1 1 1 gold.rad \
	panel.rad > amb.txt 2>&1 || fail "vtrace -av: $(cat amb.txt)"
set -- $d $(cat amb.txt)
awk -v r="$1" 'BEGIN { exit !(r > 0.005) }' || fail "gold under a coat: diffuse $d"
for k in 1 2 3; do
	eval "want=\${$k} got=\${$((k + 3))}"
	near "$got" "$want" 1e-6 "gold under a coat, -av 1 1 1: channel $k"
done

# and the base alone, fitted the same way, is as exact
roundtrip bare -norm white
set -- $(worst bare)
near "$1" 0 0.5 "no coat, -norm white: largest CIEDE2000"

# the test can fail: the readings attenuated by the coat once more (-t
# sum) miss them by more
roundtrip sum -norm white -C mirror -base sum
set -- $(worst sum)
awk -v m="$1" 'BEGIN { exit !(m > 0.5) }' ||
	fail "-base sum reproduces the readings within 0.5 ($1): the test is blind"

if [ "${ROUNDTRIP_REPORT:-0}" = 1 ]; then
	roundtrip g60 -norm white -g20 60
	roundtrip through-bare -norm white -C mirror -base bare
	roundtrip peak -norm peak -C mirror
	roundtrip quad -norm white -C mirror -interp quad
	roundtrip lngamma -norm white -C mirror -interp lngamma -angles 15,45,110
	for t in mirror bare sum g60 through-bare peak quad lngamma; do
		echo "$t: largest mean n = $(worst $t)"
	done
	awk '{ if ($3 > m) m = $3; s += $3; n++ }
		END { printf "mirror, negative angles: largest %.4f mean %.4f n %d\n",
		m, s / n, n }' rt-mirror.neg
fi
[ "$fails" -eq 0 ]
