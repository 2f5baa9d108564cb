/*
 * scene_kinds.c -- the table of primitive types the reader knows: their
 * names, argument counts, and the sanity checks of their arguments.
 */
#include "scene_int.h"

#include <math.h>
#include <string.h>

#include "base/num.h"

/* Radiance's FTINY: a smaller cone angle is "zero angle". */
#define SCENE_SPOT_MIN_ANGLE 1e-6

static const scene_kind_info kinds[] = {
	{ "plastic",  SCENE_PLASTIC,  0, 0, 5, 5 },
	{ "metal",    SCENE_METAL,    0, 0, 5, 5 },
	{ "mirror",   SCENE_MIRROR,   0, 0, 3, 3 },
	{ "light",    SCENE_LIGHT,    0, 0, 3, 3 },
	{ "glow",     SCENE_GLOW,     0, 0, 4, 4 },
	{ "plasfunc", SCENE_PLASFUNC, 2, -1, 4, -1 },
	{ "metfunc",  SCENE_METFUNC,  2, -1, 4, -1 },
	{ "BRTDfunc", SCENE_BRTDFUNC, 10, -1, 9, -1 },
	{ "plastic2", SCENE_PLASTIC2, 4, -1, 6, 6 },
	{ "metal2",   SCENE_METAL2,   4, -1, 6, 6 },
	{ "glass",    SCENE_GLASS,    0, 0, 3, 4 },
	{ "trans",    SCENE_TRANS,    0, 0, 7, 7 },
	{ "spotlight", SCENE_SPOTLIGHT, 0, 0, 7, 7 },
	{ "illum",    SCENE_ILLUM,    0, 1, 3, 3 },
	{ "mixfunc",  SCENE_MIXFUNC,  4, -1, 0, -1 },
	{ "mixfunc",  SCENE_MIXTEX,   4, -1, 0, -1 },
	{ "texfunc",  SCENE_TEXFUNC,  4, -1, 0, -1 },
	{ "colorfunc", SCENE_COLORFUNC, 4, -1, 0, -1 },
	{ "brightfunc", SCENE_BRIGHTFUNC, 2, -1, 0, -1 },
	{ "brightdata", SCENE_BRIGHTDATA, 4, -1, 0, -1 },
	{ "colordata", SCENE_COLORDATA, 8, -1, 0, -1 },
	{ "colorpict", SCENE_COLORPICT, 7, -1, 0, -1 },
	{ "sphere",   SCENE_SPHERE,   0, 0, 4, 4 },
	{ "bubble",   SCENE_BUBBLE,   0, 0, 4, 4 },
	{ "polygon",  SCENE_POLYGON,  0, 0, 9, -1 },
	{ "cone",     SCENE_CONE,     0, 0, 8, 8 },
	{ "cup",      SCENE_CUP,      0, 0, 8, 8 },
	{ "cylinder", SCENE_CYLINDER, 0, 0, 7, 7 },
	{ "tube",     SCENE_TUBE,     0, 0, 7, 7 },
	{ "ring",     SCENE_RING,     0, 0, 8, 8 },
	{ "source",   SCENE_SOURCE,   0, 0, 4, 4 },
};

/* Radiance types this reader knows of but does not render. */
static const char *const unsupported[] = {
	"dielectric", "interface", "trans2", "mist", "antimatter", "prism1",
	"prism2", "plasdata", "metdata", "transfunc", "transdata", "BSDF",
	"aBSDF", "ashik2", "WGMDfunc", "texdata", "colortext", "brighttext",
	"mixdata", "mixpict", "mixtext", "instance", "mesh", "specfunc",
	"specdata", "specpict", "spectrum", "specfile",
};

const char *
scene_kind_name(scene_kind k)
{
	size_t i;

	for (i = 0; i < sizeof kinds / sizeof kinds[0]; i++)
		if (kinds[i].kind == k)
			return kinds[i].name;
	return "?";
}

int
scene_kind_is_material(scene_kind k)
{
	return k < SCENE_FIRST_SURFACE;
}

int
scene_kind_is_texture(scene_kind k)
{
	return k >= SCENE_TEXFUNC && k < SCENE_FIRST_SURFACE;
}

int
scene_chain_material(const scene *s, int m)
{
	/* chains only point back to earlier entries, so this ends */
	while (m >= 0 && scene_kind_is_texture(s->mat[m].kind))
		m = s->mat[m].modifier;
	return m;
}

const scene_kind_info *
scene_kind_find(const scene_word *w)
{
	size_t i;

	for (i = 0; i < sizeof kinds / sizeof kinds[0]; i++)
		if (scene_word_is(w, kinds[i].name))
			return &kinds[i];
	return NULL;
}

int
scene_kind_unsupported(const scene_word *w)
{
	size_t i;

	for (i = 0; i < sizeof unsupported / sizeof unsupported[0]; i++)
		if (scene_word_is(w, unsupported[i]))
			return 1;
	return 0;
}

static double
dist3(const double *a, const double *b)
{
	return sqrt(num_sq(a[0] - b[0]) + num_sq(a[1] - b[1]) +
		num_sq(a[2] - b[2]));
}

static double
len3(const double *a)
{
	return sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
}

/*
 * A mixfunc mixes materials (and is one) when either side leads to a
 * material, else it is a texture; each side is void or a modifier defined
 * before it, and a mixture of materials takes no modifier (Radiance's
 * "inappropriate modifier").
 */
static int
mix_kind(scene_reader *r, scene_prim *p, long line)
{
	int i, mat = 0;

	for (i = 0; i < 2; i++) {
		int k;

		if (strcmp(p->str[i], "void") == 0)
			continue;
		if ((k = scene_find_material(r->s, p->str[i])) < 0)
			return err_set_at(r->e, ERR_INPUT, r->file, line,
				"mixfunc '%s': no modifier '%s' defined before it",
				p->name, p->str[i]);
		mat |= scene_chain_material(r->s, k) >= 0;
	}
	if (!mat)
		p->kind = SCENE_MIXTEX;
	else if (p->modifier >= 0)
		return err_set_at(r->e, ERR_INPUT, r->file, line,
			"mixfunc '%s' mixes materials, so it takes no modifier "
			"(void, not '%s')", p->name, r->s->mat[p->modifier].name);
	return ERR_OK;
}

/* Geometry and argument sanity beyond the counts. */
int
scene_check_prim(scene_reader *r, scene_prim *p, long line)
{
	const double *a = p->real;
	const char *t = scene_kind_name(p->kind), *n = p->name;

	switch (p->kind) {
	case SCENE_MIXFUNC:
		return mix_kind(r, p, line);
	case SCENE_SPHERE:
	case SCENE_BUBBLE:
		if (!(a[3] > 0))
			return err_set_at(r->e, ERR_INPUT, r->file, line,
				"%s '%s': radius must be positive", t, n);
		break;
	case SCENE_POLYGON: {
		double nx = 0, ny = 0, nz = 0, size = 0;
		int i, nv = p->nreal / 3;

		if (p->nreal % 3 != 0)
			return err_set_at(r->e, ERR_INPUT, r->file, line,
				"polygon '%s': %d real arguments are not whole "
				"vertices (3 per vertex)", n, p->nreal);
		for (i = 0; i < nv; i++) {
			const double *u = a + 3 * i, *v = a + 3 * ((i + 1) % nv);

			nx += (u[1] - v[1]) * (u[2] + v[2]);
			ny += (u[2] - v[2]) * (u[0] + v[0]);
			nz += (u[0] - v[0]) * (u[1] + v[1]);
			size = fmax(size, dist3(u, a));
		}
		if (!(sqrt(nx * nx + ny * ny + nz * nz) > 1e-12 * size * size) ||
		    !isfinite(nx + ny + nz))
			return err_set_at(r->e, ERR_INPUT, r->file, line,
				"polygon '%s' has no area", n);
		break;
	}
	case SCENE_CONE:
	case SCENE_CUP:
		if (!(dist3(a, a + 3) > 0))
			return err_set_at(r->e, ERR_INPUT, r->file, line,
				"%s '%s': end points coincide", t, n);
		if (a[6] < 0 || a[7] < 0 || (a[6] == 0 && a[7] == 0))
			return err_set_at(r->e, ERR_INPUT, r->file, line,
				"%s '%s': radii must be >= 0 and not both 0", t, n);
		break;
	case SCENE_CYLINDER:
	case SCENE_TUBE:
		if (!(dist3(a, a + 3) > 0))
			return err_set_at(r->e, ERR_INPUT, r->file, line,
				"%s '%s': end points coincide", t, n);
		if (!(a[6] > 0))
			return err_set_at(r->e, ERR_INPUT, r->file, line,
				"%s '%s': radius must be positive", t, n);
		break;
	case SCENE_RING:
		if (!(len3(a + 3) > 0))
			return err_set_at(r->e, ERR_INPUT, r->file, line,
				"ring '%s': normal is zero", n);
		if (a[6] < 0 || a[7] < 0 || a[6] == a[7])
			return err_set_at(r->e, ERR_INPUT, r->file, line,
				"ring '%s': radii must be >= 0 and differ", n);
		break;
	case SCENE_SOURCE:
		if (!(len3(a) > 0))
			return err_set_at(r->e, ERR_INPUT, r->file, line,
				"source '%s': direction is zero", n);
		if (!(a[3] > 0 && a[3] <= 360))
			return err_set_at(r->e, ERR_INPUT, r->file, line,
				"source '%s': angle must be in (0, 360] degrees", n);
		break;
	case SCENE_PLASTIC2:
	case SCENE_METAL2:
		/* Radiance refuses these as "roughness too small" */
		if (!(a[4] > 1e-6 && a[5] > 1e-6))
			return err_set_at(r->e, ERR_INPUT, r->file, line,
				"%s '%s': both roughnesses must exceed 1e-6", t, n);
		break;
	case SCENE_GLASS:
		/* below 1 a thin sheet would reflect totally at some angles */
		if (p->nreal == 4 && !(a[3] >= 1))
			return err_set_at(r->e, ERR_INPUT, r->file, line,
				"glass '%s': refractive index %g must be at least 1",
				n, a[3]);
		break;
	case SCENE_TRANS:
		if (!(a[5] >= 0 && a[5] <= 1 && a[6] >= 0 && a[6] <= 1))
			return err_set_at(r->e, ERR_INPUT, r->file, line,
				"trans '%s': transmissivity and transmitted "
				"specularity must be in [0, 1]", n);
		break;
	case SCENE_SPOTLIGHT:
		if (!(a[3] > SCENE_SPOT_MIN_ANGLE && a[3] <= 360))
			return err_set_at(r->e, ERR_INPUT, r->file, line,
				"spotlight '%s': cone angle must be in (0, 360] "
				"degrees", n);
		if (!(len3(a + 4) > 0))
			return err_set_at(r->e, ERR_INPUT, r->file, line,
				"spotlight '%s': aim vector is zero", n);
		break;
	case SCENE_ILLUM:
		/* the alternate material, as Radiance finds it: the latest
		 * modifier of that name before the illum */
		if (p->nstr == 1 && strcmp(p->str[0], "void") != 0) {
			int alt = scene_find_material(r->s, p->str[0]);

			if (alt < 0)
				return err_set_at(r->e, ERR_INPUT, r->file, line,
					"illum '%s': no modifier '%s' defined before it",
					n, p->str[0]);
			if (scene_kind_is_texture(r->s->mat[alt].kind) &&
			    scene_chain_material(r->s, alt) < 0)
				return err_set_at(r->e, ERR_INPUT, r->file, line,
					"illum '%s': '%s' leads to no material", n,
					p->str[0]);
		}
		break;
	case SCENE_MIRROR:
		break;
	default:
		break;
	}
	return ERR_OK;
}
