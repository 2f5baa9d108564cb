# shellcheck shell=sh disable=SC2034,SC2154
# scenes.sh -- the pictures of Westlund & Meyer (2001) as scenes, for
# scripts/demo-render, scripts/regress and scripts/bench-render (sourced,
# not run; needs $top, the source tree).
#
# A scene is a view file and a list of scene files, materials first:
#   materials  OUT/fig7-gloss*.rad, OUT/fig8-haze*.rad (glossfit,
#              scripts/demo-tiles) and OUT/paints/*.rad (flopfit,
#              scripts/demo-paints)
#   rooms      scenes/*.rad: lights, floors, backdrops, wheels, tiles
#   geometry   OUT/geom/*.rad, written by revolve and psurf from
#              cal/vase.cal and cal/shell.cal (scenes_geometry)
# Every file holds plain primitives only, so Radiance reads the same list:
#   oconv $(scene_files fig13-vases out) > fig13.oct
#   rpict -vf $(scene_view fig13-vases) -ps 1 -dj 0 fig13.oct > fig13.hdr
# with RAYPATH holding cal/ (the paints call flop.cal).

SCENES="fig07-gloss fig08-haze fig13-vases fig15-vases-coat fig16-shells"
# Small scenes of single features, for scripts/regress only.
REGRESS_SCENES="aniso alias glass pattern lights data"

TILES_GLOSS="80 60 40 20"           # 20 degree gloss, Figure 7
TILES_HAZE="10 60 110 160"          # 2 degree haze at gloss 100, Figure 8
                                    # (the stand-ins below must match)
VASE_PAINTS="gold blue red"         # left to right
SHELL_PAINT=red

# scene_view NAME: the view file
scene_view() {
	case $1 in
	fig07-*|fig08-*) echo "$top/scenes/tiles.vf" ;;
	fig13-*|fig15-*) echo "$top/scenes/vases.vf" ;;
	fig16-*) echo "$top/scenes/shells.vf" ;;
	tile) echo "$top/scenes/tile.vf" ;;
	aniso) echo "$top/scenes/aniso.vf" ;;
	alias) echo "$top/scenes/alias.vf" ;;
	glass) echo "$top/scenes/glass.vf" ;;
	pattern) echo "$top/scenes/pattern.vf" ;;
	lights) echo "$top/scenes/lights.vf" ;;
	data) echo "$top/scenes/data.vf" ;;
	esac
}

# scene_files NAME OUT: the scene files, in order
scene_files() {
	o=$2
	case $1 in
	fig07-gloss)
		for g in $TILES_GLOSS; do printf '%s ' "$o/fig7-gloss$g.rad"; done
		echo "$top/scenes/tile-room.rad $top/scenes/tiles-gloss.rad" ;;
	fig08-haze)
		for h in $TILES_HAZE; do printf '%s ' "$o/fig8-haze$h.rad"; done
		echo "$top/scenes/tile-room.rad $top/scenes/tiles-haze.rad" ;;
	fig13-vases)
		for p in $VASE_PAINTS; do printf '%s ' "$o/paints/$p-bare.rad"; done
		echo "$top/scenes/vase-room.rad $o/geom/vases-bare.rad" ;;
	fig15-vases-coat)
		for p in $VASE_PAINTS; do printf '%s ' "$o/paints/$p-mirror.rad"; done
		echo "$top/scenes/vase-room.rad $o/geom/vases-mirror.rad" ;;
	fig16-shells)
		echo "$o/paints/$SHELL_PAINT-g60.rad $o/paints/$SHELL_PAINT-g10.rad" \
			"$top/scenes/shell-room.rad $top/scenes/shell-wheels.rad" \
			"$o/geom/shells.rad" ;;
	tile)
		echo "$o/fig7-gloss60.rad $top/scenes/tile.rad" ;;
	aniso)
		echo "$o/aniso-plastic2.rad $o/aniso-metal2.rad" \
			"$top/scenes/aniso.rad" ;;
	alias) echo "$top/scenes/alias.rad" ;;
	glass) echo "$top/scenes/glass.rad" ;;
	pattern) echo "$top/scenes/pattern.rad" ;;
	lights) echo "$top/scenes/lights.rad" ;;
	data) echo "$top/scenes/data.rad" ;;
	esac
}

# scenes_standin_tiles OUT: a stand-in for each tile material that
# scripts/demo-tiles did not write (a plastic that is no fit, and says so,
# so that the pictures still render when glossfit is missing or refuses a
# tile).  Prints the stand-ins' names.
scenes_standin_tiles() {
	for pair in gloss80:.05:.0078 gloss60:.05:.0113 gloss40:.05:.0163 \
		gloss20:.05:.0263 haze10:.065:.0083 haze60:.19:.022 \
		haze110:.3:.035 haze160:.4:.05; do
		name=${pair%%:*}; rest=${pair#*:}
		case $name in
		gloss*) f="$1/fig7-$name.rad" ;;
		*) f="$1/fig8-$name.rad" ;;
		esac
		[ -e "$f" ] && continue
		mat=$(basename "$f" .rad)
		{ printf '# stand-in, not a fit: scripts/demo-tiles did not write %s\n' \
			"$mat.rad"
		  printf 'void plastic %s\n0\n0\n5 .05 .05 .05 %s %s\n' \
			"$mat" "${rest%%:*}" "${rest#*:}"
		} > "$f"
		printf '%s ' "$mat"
	done
}

# scenes_geometry BINDIR OUT: the vases and shells
scenes_geometry() {
	b=$1; o=$2
	mkdir -p "$o/geom"
	for coat in bare mirror; do
		f="$o/geom/vases-$coat.rad"
		x=-.27
		for p in $VASE_PAINTS; do
			RAYPATH="$top/cal" "$b/revolve" "$p-$coat" "vase_$p" \
				'vz(t)' 'vr(t)' 117 -f vase.cal -translate "$x" 0 0 -smooth || return 1
			x=$(awk "BEGIN { print $x + .27 }")
		done > "$f.tmp" && mv "$f.tmp" "$f" || return 1
	done
	f="$o/geom/shells.rad"
	{ RAYPATH="$top/cal" "$b/psurf" "$SHELL_PAINT-g60" shell_g60 \
		'shx(s,t)' 'shy(s,t)' 'shz(s,t)' 96 48 -f shell.cal -translate -2.5 0 0 -smooth &&
	  RAYPATH="$top/cal" "$b/psurf" "$SHELL_PAINT-g10" shell_g10 \
		'shx(s,t)' 'shy(s,t)' 'shz(s,t)' 96 48 -f shell.cal -translate 2.5 0 0 -smooth
	} > "$f.tmp" && mv "$f.tmp" "$f"
}

# scenes_aniso BINDIR OUT: glossfit's plastic2 and metal2 for aniso.rad.
scenes_aniso() {
	"$1/glossfit" -m ward-gmd -r .05 -ry .2 -n aniso-plastic2 \
		-o "$2/aniso-plastic2.rad" > /dev/null &&
	"$1/glossfit" -m ward-gmd -r .05 -ry .2 -metal -d .8 .6 .3 \
		-n aniso-metal2 -o "$2/aniso-metal2.rad" > /dev/null
}
