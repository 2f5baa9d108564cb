/*
 * mread.c -- a material from a file as a brdf_inst: the Radiance
 * materials (through src/scene), and the dispatch to the other formats'
 * readers.
 */
#include "mread.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mread_int.h"

void
mread_opts_init(mread_opts *o)
{
	memset(o, 0, sizeof *o);
	o->weighting = BRDF_WEIGHT_SRGB;
}

int
mread_load(const char *path, const char *name, const mread_opts *o,
	mread_mat **out, err_rec *e)
{
	mread_opts def;
	mread_mat *m;
	int rc;

	*out = NULL;
	if (o == NULL) {
		mread_opts_init(&def);
		o = &def;
	}
	if ((m = calloc(1, sizeof *m)) == NULL)
		return err_set(e, ERR_NOMEM, "out of memory");
	rc = mread_format(m, path, name, e);
	if (rc == 1)
		rc = mread_radiance(m, path, name, o, e);
	if (rc != ERR_OK) {
		mread_free(m);
		return rc;
	}
	*out = m;
	return ERR_OK;
}

int
mread_like(const char *path, const char *raypath, int weighting,
	mread_mat **m, brdf_inst *b, err_rec *e)
{
	mread_opts o;
	int rc;

	mread_opts_init(&o);
	o.raypath = raypath;
	o.weighting = weighting;
	if ((rc = mread_load(path, NULL, &o, m, e)) == ERR_OK)
		*b = (*m)->b;
	return rc;
}

void
mread_free(mread_mat *m)
{
	if (m == NULL)
		return;
	mread_func_free(&m->fn);
	if (m->have_scene)
		scene_free(&m->sc);
	free(m);
}

const brdf_inst *
mread_inst(const mread_mat *m)
{
	return &m->b;
}

double
mread_rotation(const mread_mat *m)
{
	return m->rotation;
}

const char *
mread_title(const mread_mat *m)
{
	return m->title;
}

const char *
mread_note(const mread_mat *m)
{
	return m->note;
}

int
mread_check(mread_mat *m, err_rec *e)
{
	if (!m->fn.failed)
		return ERR_OK;
	m->fn.failed = 0;
	*e = m->fn.err;
	err_prefix(e, "%s", m->title);
	return e->code != ERR_OK ? e->code : ERR_INPUT;
}

/* ---- Radiance ----------------------------------------------------------- */

static int
is_reflecting(scene_kind k)
{
	switch (k) {
	case SCENE_PLASTIC: case SCENE_METAL: case SCENE_MIRROR:
	case SCENE_PLASFUNC: case SCENE_METFUNC: case SCENE_BRTDFUNC:
	case SCENE_PLASTIC2: case SCENE_METAL2:
		return 1;
	default:
		return 0;
	}
}

/* The material to read: the one called name, or the file's only one. */
static int
pick(const scene *s, const char *path, const char *name, err_rec *e)
{
	int i, n = 0, last = -1;
	char list[300] = "";

	if (name != NULL) {
		if ((i = scene_find_material(s, name)) < 0)
			return err_set_at(e, ERR_INPUT, path, 0, "no material "
			    "'%s'", name);
		if (!is_reflecting(s->mat[i].kind))
			return err_set_at(e, ERR_INPUT, s->mat[i].loc.file,
			    s->mat[i].loc.line, "%s '%s' is no material the "
			    "meter reads (plastic, metal, plastic2, metal2, "
			    "mirror, plasfunc, metfunc, BRTDfunc)",
			    scene_kind_name(s->mat[i].kind), name);
		return i;
	}
	for (i = 0; i < s->nmat; i++) {
		if (!is_reflecting(s->mat[i].kind) ||
		    scene_find_material(s, s->mat[i].name) != i)
			continue;
		if (n < 6)
			snprintf(list + strlen(list), sizeof list - strlen(list),
			    "%s%s", n ? ", " : "", s->mat[i].name);
		n++;
		last = i;
	}
	if (n == 0)
		return err_set_at(e, ERR_INPUT, path, 0, "no material the "
		    "meter reads (plastic, metal, plastic2, metal2, mirror, "
		    "plasfunc, metfunc, BRTDfunc)");
	if (n > 1)
		return err_set_at(e, ERR_INPUT, path, 0, "%d materials (%s%s): "
		    "name the one to read", n, list, n > 6 ? ", ..." : "");
	return last;
}

/* The angular deviation about the mirror direction at which the lobe
 * falls to exp(-1/2) of its peak, in the plane of incidence at 20
 * degrees: where the meter should look closely.  1 rad when it has no
 * peak there. */
static double
probe_width(const brdf_inst *b)
{
	double t = 20.0 * NUM_DEGREE, f0, d, prev = 0.0;
	vec3 l = v3(-sin(t), 0.0, cos(t));

	f0 = brdf_lobe(b, l, v3(sin(t), 0.0, cos(t)));
	if (!(f0 > 0.0))
		return 1.0;
	for (d = 1e-5; d < 1.0; d *= 1.25) {
		double f = brdf_lobe(b, l, v3(sin(t + d), 0.0, cos(t + d)));

		if (!(f > f0 * exp(-0.5)))
			return d > 1e-5 ? 0.5 * (d + prev) : d;
		prev = d;
	}
	return 1.0;
}

static double
func_width(const double *p)
{
	return p[0];
}

/* plasfunc, metfunc, BRTDfunc: a model of the material's own. */
static int
read_func(mread_mat *m, const scene_prim *d, const mread_opts *o,
	err_rec *e)
{
	brdf_model *md = &m->model;
	brdf_inst *b = &m->b;
	int i, rc;

	if ((rc = mread_func_make(m, d, o, e)) != ERR_OK)
		return rc;
	md->name = scene_kind_name(d->kind);
	md->summary = "the material's own function, evaluated by gonio's .cal "
	    "evaluator";
	md->has_lobe = 1;
	md->roughness = -1;
	md->asymmetric = 1;
	md->lobe_ctx = mread_func_lobe;
	md->width = func_width;
	b->model = md;
	b->ctx = &m->fn;
	if (d->kind == SCENE_BRTDFUNC) {
		/* rho = front / pi + f: as C (1 - s)/pi + s (f / s), with s
		 * leaving C within [0, 1] */
		double top = fmax(d->real[0], fmax(d->real[1], d->real[2]));

		b->spec = fmin(0.5, fmax(1.0 - top, 1e-3));
		for (i = 0; i < 3; i++)
			b->colour[i] = d->real[i] / (1.0 - b->spec);
		m->fn.scale = 1.0 / b->spec;
	} else {
		for (i = 0; i < 3; i++)
			b->colour[i] = d->real[i];
		b->spec = d->real[3];
		b->metal = d->kind == SCENE_METFUNC;
	}
	b->p[0] = probe_width(b);
	return ERR_OK;
}

static int
read_prim(mread_mat *m, const scene_prim *d, const mread_opts *o,
	err_rec *e)
{
	brdf_inst *b = &m->b;
	const brdf_model *gmd = brdf_find("ward-gmd");
	double lo = gmd->params[0].lo;
	int i, rc;

	switch (d->kind) {
	case SCENE_PLASFUNC: case SCENE_METFUNC: case SCENE_BRTDFUNC:
		return read_func(m, d, o, e);
	default:
		break;
	}
	brdf_inst_init(b, gmd);
	for (i = 0; i < 3; i++)
		b->colour[i] = d->real[i];
	b->metal = d->kind != SCENE_PLASTIC && d->kind != SCENE_PLASTIC2;
	if (d->kind == SCENE_MIRROR) {
		b->spec = 1.0;
		brdf_inst_set(b, 0, lo);
		snprintf(m->note, sizeof m->note, "a mirror read as a metal of "
		    "alpha %g", lo);
	} else if (d->kind == SCENE_PLASTIC2 || d->kind == SCENE_METAL2) {
		double u[3];

		b->spec = d->real[3];
		brdf_inst_set(b, 0, d->real[4]);
		brdf_inst_set(b, 1, d->real[5]);
		if ((rc = mread_func_vector(d, o, u, e)) != ERR_OK)
			return rc;
		if (!(hypot(u[0], u[1]) > 1e-9 * fabs(u[2])))
			return err_set_at(e, ERR_INPUT, d->loc.file, d->loc.line,
			    "%s '%s': the orientation (%g %g %g) is along the "
			    "normal", scene_kind_name(d->kind), d->name, u[0],
			    u[1], u[2]);
		m->rotation = atan2(u[1], u[0]) / NUM_DEGREE;
	} else {
		b->spec = d->real[3];
		if (d->real[4] < lo) {
			brdf_inst_set(b, 0, lo);
			snprintf(m->note, sizeof m->note, "roughness %g read as "
			    "%g: the Fresnel estimate of a smooth %s is not "
			    "modelled", d->real[4], lo, scene_kind_name(d->kind));
		} else {
			brdf_inst_set(b, 0, d->real[4]);
		}
	}
	if ((rc = brdf_inst_finish(b, e)) != ERR_OK)
		return err_set_at(e, rc, d->loc.file, d->loc.line, "%s '%s': %s",
		    scene_kind_name(d->kind), d->name, e->msg);
	return ERR_OK;
}

int
mread_radiance(mread_mat *m, const char *path, const char *name,
	const mread_opts *o, err_rec *e)
{
	scene_opts so;
	const scene_prim *d;
	int k, rc;

	memset(&so, 0, sizeof so);
	scene_init(&m->sc);
	m->have_scene = 1;
	if ((rc = scene_read_file(&m->sc, path, &so, e)) != ERR_OK)
		return rc;
	if ((k = pick(&m->sc, path, name, e)) < 0)
		return k;
	d = &m->sc.mat[k];
	snprintf(m->title, sizeof m->title, "%s '%s' (%s:%ld)",
	    scene_kind_name(d->kind), d->name, d->loc.file, d->loc.line);
	if ((rc = read_prim(m, d, o, e)) != ERR_OK)
		return rc;
	if (d->modifier >= 0) {
		size_t n = strlen(m->note);

		snprintf(m->note + n, sizeof m->note - n, "%s%s '%s' not "
		    "applied", n ? "; " : "",
		    scene_kind_name(m->sc.mat[d->modifier].kind),
		    m->sc.mat[d->modifier].name);
	}
	return ERR_OK;
}
