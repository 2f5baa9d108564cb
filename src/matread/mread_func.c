/*
 * mread_func.c -- plasfunc, metfunc and BRTDfunc lobes through the .cal
 * evaluator, seen as vtrace shades them (render_shade.c's dir_func): the
 * function's BRDF toward the light, values at or below 1e-6 dropped.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mread_int.h"

enum { V_DX, V_DY, V_DZ, V_NX, V_NY, V_NZ, V_PX, V_PY, V_PZ, V_RDOT, V_NXP,
	V_NYP, V_NZP, V_RDOTP, V_CRP, V_CGP, V_CBP, V_T, V_S, V_COUNT };

static const char *const var_names[V_COUNT] = {
	"Dx", "Dy", "Dz", "Nx", "Ny", "Nz", "Px", "Py", "Pz", "Rdot", "NxP",
	"NyP", "NzP", "RdotP", "CrP", "CgP", "CbP", "T", "S"
};

/* What the renderer drops (Radiance's FTINY). */
#define MREAD_TINY 1e-6

static int
located(const scene_prim *d, err_rec *e, int rc)
{
	if (e != NULL && e->file[0] == '\0') {
		char msg[sizeof e->msg];

		snprintf(msg, sizeof msg, "%s", e->msg);
		err_set_at(e, rc, d->loc.file, d->loc.line, "%s '%s': %s",
		    scene_kind_name(d->kind), d->name, msg);
	}
	return rc;
}

/* A program with the ray variables, file (unless ".") and the extra
 * definitions text (may be NULL), linked. */
static int
program(mread_func *f, const scene_prim *d, const char *file,
	const char *text, const mread_opts *o, err_rec *e)
{
	int rc, i;

	if ((f->prog = cal_prog_new(NULL, e)) == NULL)
		return located(d, e, e->code ? e->code : ERR_NOMEM);
	if ((rc = cal_prog_set_path(f->prog, o->raypath, e)) != ERR_OK ||
	    (rc = cal_prog_add_ray_vars(f->prog, e)) != ERR_OK ||
	    (strcmp(file, ".") != 0 &&
	    (rc = cal_prog_load_file(f->prog, file, e)) != ERR_OK) ||
	    (text != NULL && (rc = cal_prog_load_string(f->prog, d->loc.file,
	    text, e)) != ERR_OK) ||
	    (rc = cal_prog_link(f->prog, e)) != ERR_OK)
		return located(d, e, rc);
	for (i = 0; i < V_COUNT; i++)
		if ((f->var[i] = cal_prog_external(f->prog, var_names[i], e)) < 0)
			return located(d, e, f->var[i]);
	if ((f->st = cal_state_new(f->prog, e)) == NULL)
		return located(d, e, ERR_NOMEM);
	return ERR_OK;
}

/* The ray toward the viewer v at the origin of a sample facing +z. */
static void
set_ray(mread_func *f, vec3 v)
{
	const double val[V_COUNT] = {
		-v.x, -v.y, -v.z, 0, 0, 1, 0, 0, 0, v.z, 0, 0, 1, v.z,
		f->col[0], f->col[1], f->col[2], 1, 1
	};
	int i;

	cal_state_new_ray(f->st);
	for (i = 0; i < V_COUNT; i++)
		cal_state_set(f->st, f->var[i], val[i]);
	cal_state_set_args(f->st, f->args, f->nargs);
}

double
mread_func_lobe(void *ctx, const double *p, vec3 l, vec3 v)
{
	mread_func *f = ctx;
	double args[4] = { l.x, l.y, l.z, 0.0 }, c[3] = { 0, 0, 0 }, val;
	int i;

	(void)p;
	if (l.z <= MREAD_TINY || v.z <= 0.0)
		return 0.0;
	set_ray(f, v);
	for (i = 0; i < 3; i++) {
		err_rec e;

		if (f->same[i] != i) {
			c[i] = c[f->same[i]];
		} else if (f->fn[i] >= 0 &&
		    cal_call(f->st, f->fn[i], args, 4, &c[i], &e) != ERR_OK) {
			if (e.code == CAL_ERR_COMPUTE)
				return 0.0;     /* the renderer skips the sample */
			if (!f->failed) {
				f->err = e;
				f->failed = 1;
			}
			return 0.0;     /* the reading is void: mread_check */
		}
		if (!f->brtd)
			break;
	}
	if (!f->brtd)
		return c[0] > MREAD_TINY ? c[0] : 0.0;
	val = f->wt[0] * c[0] + f->wt[1] * c[1] + f->wt[2] * c[2];
	return val > MREAD_TINY ? val * f->scale : 0.0;
}

/* A BRTDfunc's mirror coefficients must vanish at every angle of view
 * (the meter integrates no mirror); its transmission does not reflect. */
static int
no_mirror(mread_func *f, const scene_prim *d, err_rec *e)
{
	int i, k, var;

	for (i = 0; i < 3; i++) {
		char name[32];

		snprintf(name, sizeof name, "mread.mirror%d", i);
		if ((var = cal_prog_variable(f->prog, name, e)) < 0)
			return located(d, e, var);
		for (k = 0; k < 90; k++) {
			double t = k * NUM_DEGREE, c;
			int rc;

			set_ray(f, v3(sin(t), 0.0, cos(t)));
			if ((rc = cal_eval_var(f->st, var, &c, e)) != ERR_OK)
				return located(d, e, rc);
			if (fabs(c) > MREAD_TINY)
				return err_set_at(e, ERR_INPUT, d->loc.file,
				    d->loc.line, "BRTDfunc '%s': mirror "
				    "coefficient '%s' is %g at %d degrees: the "
				    "meter reads no mirror (only the functions "
				    "and the diffuse part)", d->name, d->str[i], c, k);
		}
	}
	return ERR_OK;
}

int
mread_func_make(mread_mat *m, const scene_prim *d, const mread_opts *o,
	err_rec *e)
{
	mread_func *f = &m->fn;
	int brtd = d->kind == SCENE_BRTDFUNC, nfixed = brtd ? 10 : 2, i, rc;
	char text[1200];

	if (d->nstr > nfixed)
		return err_set_at(e, ERR_INPUT, d->loc.file, d->loc.line,
		    "%s '%s': transform arguments ('%s' ...) are not supported",
		    scene_kind_name(d->kind), d->name, d->str[nfixed]);
	if (brtd) {
		size_t n = 0;

		for (i = 0; i < 3; i++) {
			if (strchr(d->str[i], ';') != NULL)
				return err_set_at(e, ERR_INPUT, d->loc.file,
				    d->loc.line, "BRTDfunc '%s': ';' in expression "
				    "'%s'", d->name, d->str[i]);
			n += (size_t)snprintf(text + n, n < sizeof text ?
			    sizeof text - n : 0, "mread.mirror%d = %s; ", i,
			    d->str[i]);
		}
		if (n >= sizeof text)
			return err_set_at(e, ERR_INPUT, d->loc.file, d->loc.line,
			    "BRTDfunc '%s': mirror expressions too long", d->name);
	}
	f->args = d->real;
	f->nargs = d->nreal;
	if ((rc = program(f, d, d->str[nfixed - 1], brtd ? text : NULL, o,
	    e)) != ERR_OK)
		return rc;
	if (brtd && (rc = no_mirror(f, d, e)) != ERR_OK)
		return rc;
	f->brtd = brtd;
	f->scale = 1.0;
	brdf_weights(o->weighting, f->wt);
	for (i = 0; i < 3; i++) {
		const char *name = brtd ? d->str[6 + i] : d->str[0];
		int j;

		f->col[i] = brtd ? 1.0 : d->real[i];
		f->same[i] = i;
		f->fn[i] = -1;
		if (strcmp(name, "0") == 0 || (!brtd && i > 0))
			continue;
		for (j = 0; j < i; j++)
			if (strcmp(name, d->str[6 + j]) == 0)
				f->same[i] = j;
		if (f->same[i] != i)
			continue;
		if ((f->fn[i] = cal_prog_function(f->prog, name, 4, e)) < 0)
			return located(d, e, f->fn[i]);
	}
	return ERR_OK;
}

void
mread_func_free(mread_func *f)
{
	cal_state_free(f->st);
	cal_prog_free(f->prog);
	memset(f, 0, sizeof *f);
}

int
mread_func_vector(const scene_prim *d, const mread_opts *o, double u[3],
	err_rec *e)
{
	mread_func f;
	char text[1200];
	int i, rc = ERR_OK;

	if (d->nstr > 4)
		return err_set_at(e, ERR_INPUT, d->loc.file, d->loc.line,
		    "%s '%s': transform arguments ('%s' ...) are not supported",
		    scene_kind_name(d->kind), d->name, d->str[4]);
	for (i = 0; i < 3; i++)
		if (strchr(d->str[i], ';') != NULL)
			return err_set_at(e, ERR_INPUT, d->loc.file, d->loc.line,
			    "%s '%s': ';' in expression '%s'",
			    scene_kind_name(d->kind), d->name, d->str[i]);
	if (snprintf(text, sizeof text, "mread.ux = %s; mread.uy = %s; "
	    "mread.uz = %s;", d->str[0], d->str[1], d->str[2]) >=
	    (int)sizeof text)
		return err_set_at(e, ERR_INPUT, d->loc.file, d->loc.line,
		    "%s '%s': orientation expressions too long",
		    scene_kind_name(d->kind), d->name);
	memset(&f, 0, sizeof f);
	for (i = 0; i < 3; i++)
		f.col[i] = d->real[i];
	f.args = d->real;
	f.nargs = d->nreal;
	if ((rc = program(&f, d, d->str[3], text, o, e)) == ERR_OK) {
		static const char *const names[3] = { "mread.ux", "mread.uy",
			"mread.uz" };

		set_ray(&f, v3(0, 0, 1));
		for (i = 0; i < 3 && rc == ERR_OK; i++) {
			int var = cal_prog_variable(f.prog, names[i], e);

			rc = var < 0 ? var : cal_eval_var(f.st, var, &u[i], e);
		}
		if (rc != ERR_OK)
			rc = located(d, e, rc);
	}
	mread_func_free(&f);
	return rc;
}
