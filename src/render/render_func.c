/*
 * render_func.c -- plasfunc, metfunc, BRTDfunc and texfunc through the .cal
 * evaluator.  Each material or texture gets its own linked program (its
 * function file plus, for BRTDfunc, its six coefficient expressions and,
 * for texfunc, its three perturbation expressions as variables, which the
 * evaluator caches per ray as Radiance does); modifiers that differ only
 * in their real arguments share one program (a smoothed mesh has a
 * texfunc per triangle).  Each thread gets evaluation states per function
 * material, and one per texture program: a texture is evaluated at once,
 * never interleaved with another.
 */
#include "render_func.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cal/cal.h"

/* Ray variables in the order cal_prog_add_ray_vars declares them. */
enum { V_DX, V_DY, V_DZ, V_NX, V_NY, V_NZ, V_PX, V_PY, V_PZ, V_RDOT, V_NXP,
	V_NYP, V_NZP, V_RDOTP, V_CRP, V_CGP, V_CBP, V_T, V_S, V_COUNT };

static const char *const var_names[V_COUNT] = {
	"Dx", "Dy", "Dz", "Nx", "Ny", "Nz", "Px", "Py", "Pz", "Rdot", "NxP",
	"NyP", "NzP", "RdotP", "CrP", "CgP", "CbP", "T", "S"
};

static const char *const coef_names[6] = {
	"vtrace.rrefl", "vtrace.grefl", "vtrace.brefl",
	"vtrace.rtrns", "vtrace.gtrns", "vtrace.btrns"
};

static const char *const pert_names[3] = {
	"vtrace.xpert", "vtrace.ypert", "vtrace.zpert"
};

static const char *const orient_names[3] = {
	"vtrace.ux", "vtrace.uy", "vtrace.uz"
};

static const char *const colour_names[3] = {
	"vtrace.red", "vtrace.green", "vtrace.blue"
};

static const char *const coord_names[RT_DATA_MAXDIM] = {
	"vtrace.x0", "vtrace.x1", "vtrace.x2", "vtrace.x3", "vtrace.x4"
};

struct rt_func {
	cal_prog *prog;
	int fn[3];              /* function per channel, -1 for "0" */
	int same[3];            /* channel whose value this one copies */
	int coef[6];            /* BRTDfunc coefficient variables, texfunc
				   perturbation (the first three), -1 for "0" */
	int var[V_COUNT];
	int owner;              /* the material that made the program */
	int has_xf;             /* plastic2, metal2: transform arguments */
	rt_xf xf;
	int fn_nargs[3];        /* data patterns: arguments of fn[] */
	rt_data *data[3];       /* data patterns: the arrays per channel (the
				   same one repeated when files repeat) */
	int ncoord;             /* data patterns: coordinates */
};

/* Per-thread: two states per material (NULL for other materials), one
 * for shading and one for shadow rays passing through, so a shadow test
 * never disturbs the variables of the point being shaded. */
typedef struct func_thread {
	cal_state **st;
	int n;
} func_thread;

static int
is_aniso(const rt_mat *m)
{
	return m->kind == RT_PLASTIC2 || m->kind == RT_METAL2;
}

static int
is_pattern(const rt_mat *m)
{
	return m->kind == RT_COLORFUNC || m->kind == RT_BRIGHTFUNC;
}

static int
is_data(const rt_mat *m)
{
	return m->kind == RT_BRIGHTDATA || m->kind == RT_COLORDATA ||
		m->kind == RT_COLORPICT;
}

static int
is_mix(const rt_mat *m)
{
	return m->kind == RT_MIXFUNC || m->kind == RT_MIXTEX;
}

static int
is_func(const rt_mat *m)
{
	return m->kind == RT_PLASFUNC || m->kind == RT_METFUNC ||
		m->kind == RT_BRTDFUNC || rt_is_texture(m->kind) || is_aniso(m) ||
		is_mix(m) || is_data(m);
}

/* Textures, patterns and orientations are evaluated at once, never
 * interleaved with another, so the materials sharing a program share its
 * states. */
static int
shares_state(const rt_mat *m)
{
	return rt_is_texture(m->kind) || is_aniso(m);
}

static void
add_warning(render_ctx *c, const err_rec *w)
{
	char buf[1200];

	if (c->nwarn >= RT_PLAN_MAX)
		return;
	if (w->file[0])
		snprintf(buf, sizeof buf, "%s:%ld: %s", w->file, w->line, w->msg);
	else
		snprintf(buf, sizeof buf, "%s", w->msg);
	if ((c->warn[c->nwarn] = strdup(buf)) != NULL)
		c->nwarn++;
}

/* Give a cal error the material's location unless it has its own. */
static int
mat_error(const rt_mat *m, err_rec *e, int rc)
{
	if (e != NULL && e->file[0] == '\0') {
		char msg[sizeof e->msg];

		snprintf(msg, sizeof msg, "%s", e->msg);
		err_set_at(e, rc, m->def->loc.file, m->def->loc.line, "%s '%s': %s",
			scene_kind_name(m->def->kind), m->def->name, msg);
	}
	return rc;
}

/* Same type, function file and strings: the same program. */
static int
same_program(const scene_prim *a, const scene_prim *b)
{
	int i;

	if (a->kind != b->kind || a->nstr != b->nstr)
		return 0;
	for (i = 0; i < a->nstr; i++)
		if (strcmp(a->str[i], b->str[i]) != 0)
			return 0;
	return 1;
}

/*
 * The data of brightdata (one file), colordata (three, the same file
 * read once) or colorpict (a picture), found on the function path, and
 * the number of coordinates their expressions must give.
 */
static int
load_data(render_ctx *c, rt_mat *m, struct rt_func *f, err_rec *e)
{
	const scene_prim *d = m->def;
	char path[4096];
	int i, n = m->kind == RT_BRIGHTDATA ? 1 : 3, first = n == 1 ? 1 : 3;
	int rc;

	if (m->kind == RT_COLORPICT) {
		if ((rc = scene_find_file(d->str[3], c->o.raypath, path,
			sizeof path, e)) != ERR_OK ||
		    (rc = rt_pict_load(path, f->data, e)) != ERR_OK)
			return mat_error(m, e, rc);
		f->ncoord = 2;
		return ERR_OK;
	}
	for (i = 0; i < n; i++) {
		if (i > 0 && strcmp(d->str[first], d->str[first + i]) == 0)
			continue;       /* the first file again: its values */
		if ((rc = scene_find_file(d->str[first + i], c->o.raypath, path,
			sizeof path, e)) != ERR_OK ||
		    (rc = rt_data_load(path, d->str[first + i], &f->data[i],
			e)) != ERR_OK)
			return mat_error(m, e, rc);
		if (i > 0 && f->data[i]->nd != f->data[0]->nd)
			return err_set_at(e, ERR_INPUT, d->loc.file, d->loc.line,
				"%s '%s': '%s' has %d dimensions, '%s' %d",
				scene_kind_name(d->kind), d->name, d->str[first + i],
				f->data[i]->nd, d->str[first], f->data[0]->nd);
	}
	f->ncoord = f->data[0]->nd;
	return ERR_OK;
}

/* A data pattern's functions of the values (p_data.c): brightdata's of
 * one, the first of colordata's and colorpict's of all three, the others
 * of their own channel's value when they take fewer than three. */
static int
data_functions(rt_mat *m, struct rt_func *f, err_rec *e)
{
	const scene_prim *d = m->def;
	int i, np;

	for (i = 0; i < (m->kind == RT_BRIGHTDATA ? 1 : 3); i++) {
		f->same[i] = i;
		f->fn_nargs[i] = m->kind == RT_BRIGHTDATA ? 1 : 3;
		if (i > 0 && cal_prog_lookup(f->prog, d->str[i], &np) >= 0 &&
		    np < 3)
			f->fn_nargs[i] = 1;
		if ((f->fn[i] = cal_prog_function(f->prog, d->str[i],
			f->fn_nargs[i], e)) < 0)
			return mat_error(m, e, f->fn[i]);
	}
	return ERR_OK;
}

static int
prepare_one(render_ctx *c, rt_mat *m, err_rec *e)
{
	const scene_prim *d = m->def;
	int brtd = m->kind == RT_BRTDFUNC, tex = m->kind == RT_TEXFUNC;
	int aniso = is_aniso(m), pat = is_pattern(m) || is_mix(m);
	int cfunc = m->kind == RT_COLORFUNC, mix = is_mix(m), dat = is_data(m);
	int dfirst = m->kind == RT_BRIGHTDATA ? 3 : m->kind == RT_COLORDATA ?
		7 : 5;                  /* data: the first coordinate */
	int nfixed = brtd ? 10 : tex || aniso || cfunc || mix ? 4 : 2;
	int nexpr = brtd ? 6 : tex || aniso || cfunc ? 3 : pat ? 1 : 0;
	int eoff = mix ? 2 : 0;         /* the first expression's string */
	const char *const *expr_names = tex ? pert_names : aniso ?
		orient_names : pat ? colour_names : coef_names;
	const char *file;
	struct rt_func *f;
	int i, rc;

	f = calloc(1, sizeof *f);
	if (f == NULL)
		return err_set(e, ERR_NOMEM, "out of memory");
	m->func = f;
	f->owner = (int)(m - c->mats);
	if (dat) {
		if ((rc = load_data(c, m, f, e)) != ERR_OK)
			return rc;
		nfixed = dfirst + f->ncoord;
		nexpr = f->ncoord;
		eoff = dfirst;
		expr_names = coord_names;
		if (d->nstr < nfixed)
			return err_set_at(e, ERR_INPUT, d->loc.file, d->loc.line,
				"%s '%s': its data need %d coordinate expressions, "
				"it gives %d", scene_kind_name(d->kind), d->name,
				f->ncoord, d->nstr - dfirst);
	}
	file = d->str[(dat ? dfirst : nfixed) - 1];
	/* a pattern's or an orientation's transform places the function */
	if (d->nstr > nfixed && !aniso && !pat && !dat)
		return err_set_at(e, ERR_INPUT, d->loc.file, d->loc.line,
			"%s '%s': transform arguments ('%s' ...) are not supported",
			scene_kind_name(d->kind), d->name, d->str[nfixed]);
	if (d->nstr > nfixed) {
		f->has_xf = 1;
		if ((rc = rt_xf_parse(&f->xf, d->nstr - nfixed, d->str + nfixed,
			e)) != ERR_OK)
			return mat_error(m, e, rc);
	}
	f->prog = cal_prog_new(NULL, e);
	if (f->prog == NULL)
		return mat_error(m, e, e ? e->code : ERR_NOMEM);
	if ((rc = cal_prog_set_path(f->prog, c->o.raypath, e)) != ERR_OK ||
	    (rc = cal_prog_add_ray_vars(f->prog, e)) != ERR_OK)
		return mat_error(m, e, rc);
	if (strcmp(file, ".") != 0 &&
	    (rc = cal_prog_load_file(f->prog, file, e)) != ERR_OK)
		return mat_error(m, e, rc);
	for (i = 0; i < nexpr; i++) {
		char name[64], *text;
		size_t len = strlen(d->str[eoff + i]) + 32;

		if (strchr(d->str[eoff + i], ';') != NULL)
			return err_set_at(e, ERR_INPUT, d->loc.file, d->loc.line,
				"%s '%s': ';' in expression '%s'",
				scene_kind_name(d->kind), d->name, d->str[eoff + i]);
		text = malloc(len);
		if (text == NULL)
			return err_set(e, ERR_NOMEM, "out of memory");
		snprintf(text, len, "%s = %s;", expr_names[i],
			d->str[eoff + i]);
		snprintf(name, sizeof name, "%s:%ld", d->loc.file, d->loc.line);
		rc = cal_prog_load_string(f->prog, name, text, e);
		free(text);
		if (rc != ERR_OK)
			return mat_error(m, e, rc);
	}
	if ((rc = cal_prog_link(f->prog, e)) != ERR_OK)
		return mat_error(m, e, rc);
	for (i = 0; i < V_COUNT; i++)
		if ((f->var[i] = cal_prog_external(f->prog, var_names[i], e)) < 0)
			return mat_error(m, e, f->var[i]);
	for (i = 0; i < 3; i++) {
		const char *name = brtd ? d->str[6 + i] : d->str[0];
		int j;

		f->same[i] = i;
		f->fn[i] = -1;
		if (tex || aniso || pat || dat || strcmp(name, "0") == 0)
			continue;
		for (j = 0; j < i; j++)
			if (strcmp(name, brtd ? d->str[6 + j] : d->str[0]) == 0)
				f->same[i] = j;
		if (f->same[i] != i)
			continue;
		if ((f->fn[i] = cal_prog_function(f->prog, name, 4, e)) < 0)
			return mat_error(m, e, f->fn[i]);
	}
	for (i = 0; i < 6; i++) {
		f->coef[i] = -1;
		if (i >= nexpr || strcmp(d->str[eoff + i], "0") == 0)
			continue;
		if ((f->coef[i] = cal_prog_variable(f->prog, expr_names[i], e)) < 0)
			return mat_error(m, e, f->coef[i]);
		if (brtd && i >= 3)
			c->has_trans = 1;
	}
	if (dat && (rc = data_functions(m, f, e)) != ERR_OK)
		return rc;
	for (i = 0; i < (int)cal_prog_warning_count(f->prog); i++)
		add_warning(c, cal_prog_warning(f->prog, (size_t)i));
	return ERR_OK;
}

int
rt_func_prepare(render_ctx *c, err_rec *e)
{
	int i, j, rc, last = -1;

	for (i = 0; i < c->nmats; i++) {
		rt_mat *m = &c->mats[i];

		if (!m->used || !is_func(m))
			continue;
		c->do_func = 1;
		/* the latest program first: meshes repeat it back to back */
		for (j = last; j >= 0; j--)
			if (c->mats[j].func != NULL &&
			    c->mats[j].func->owner == j &&
			    same_program(c->mats[j].def, m->def))
				break;
		if (j >= 0) {
			m->func = c->mats[j].func;
			continue;
		}
		if ((rc = prepare_one(c, m, e)) != ERR_OK)
			return rc;
		last = i;
	}
	return ERR_OK;
}

void
rt_func_free(render_ctx *c)
{
	int i;

	/* backwards: a program's sharers come after its owner */
	for (i = c->nmats - 1; i >= 0; i--) {
		struct rt_func *f = c->mats[i].func;

		c->mats[i].func = NULL;
		if (f != NULL && f->owner == i) {
			int k;

			for (k = 0; k < 3; k++)
				rt_data_free(f->data[k]);
			cal_prog_free(f->prog);
			free(f);
		}
	}
}

void *
rt_func_thread_new(const render_ctx *c)
{
	func_thread *ft;
	int i;

	if (!c->do_func)
		return NULL;
	ft = calloc(1, sizeof *ft);
	if (ft == NULL)
		return NULL;
	ft->n = 2 * c->nmats;
	ft->st = calloc((size_t)ft->n, sizeof *ft->st);
	if (ft->st == NULL) {
		free(ft);
		return NULL;
	}
	for (i = 0; i < c->nmats; i++) {
		const rt_mat *m = &c->mats[i];

		if (m->func == NULL || (shares_state(m) && m->func->owner != i))
			continue;
		ft->st[2 * i] = cal_state_new(m->func->prog, NULL);
		ft->st[2 * i + 1] = cal_state_new(m->func->prog, NULL);
	}
	return ft;
}

void
rt_func_thread_free(void *state)
{
	func_thread *ft = state;
	int i;

	if (ft == NULL)
		return;
	for (i = 0; i < ft->n; i++)
		cal_state_free(ft->st[i]);
	free(ft->st);
	free(ft);
}

/*
 * A failed evaluation: a compute error skips the sample (the caller counts
 * it); any other error marks the pixel and the first is kept, with the
 * material named, for render_image to stop on (or, with keep_going, to
 * report).
 */
static int
func_failure(rt_thread *t, const rt_mat *m, err_rec *e)
{
	if (e->code == CAL_ERR_COMPUTE)
		return -1;
	t->pixel_failed = 1;
	if (!t->func_failed) {
		t->func_err = *e;
		err_prefix(&t->func_err, "%s '%s'", scene_kind_name(m->def->kind),
			m->def->name);
		t->func_failed = 1;
	}
	return -1;
}

static cal_state *
state_of(rt_thread *t, const rt_mat *m, int shadow)
{
	func_thread *ft = t->func_state;
	int k = shares_state(m) && m->func != NULL ? m->func->owner :
		(int)(m - t->c->mats);
	int i = 2 * k + (shadow != 0);

	if (ft == NULL || i < 0 || i >= ft->n)
		return NULL;
	return ft->st[i];
}

int
rt_func_set_ray(rt_thread *t, const rt_mat *m, int shadow,
	const rt_func_ray *r)
{
	cal_state *st = state_of(t, m, shadow);
	const struct rt_func *f = m->func;
	vec3 d = r->d, n = r->n, p = r->p, np = r->np;
	double dist = r->t, scale = 1;
	int i;

	if (st == NULL || f == NULL)
		return -1;
	if (f->has_xf) {
		/* the function sees the ray in its own coordinates */
		d = rt_xf_inv_dir(&f->xf, d);
		n = rt_xf_inv_dir(&f->xf, n);
		np = rt_xf_inv_dir(&f->xf, np);
		p = rt_xf_inv_point(&f->xf, p);
		scale = 1 / f->xf.sca;
		dist *= scale;
	}
	const double v[V_COUNT] = {
		d.x, d.y, d.z, n.x, n.y, n.z, p.x, p.y, p.z, r->rdot, np.x, np.y,
		np.z, num_clamp(r->rdotp, -1, 1), r->col[0], r->col[1], r->col[2],
		dist, scale
	};

	cal_state_new_ray(st);
	for (i = 0; i < V_COUNT; i++)
		cal_state_set(st, f->var[i], v[i]);
	cal_state_set_args(st, m->def->real, m->def->nreal);
	return 0;
}

int
rt_func_brdf(rt_thread *t, const rt_mat *m, vec3 l, double omega,
	double f[3])
{
	cal_state *st = state_of(t, m, 0);
	const struct rt_func *fn = m->func;
	double args[4] = { l.x, l.y, l.z, omega };
	int i;

	f[0] = f[1] = f[2] = 0;
	if (st == NULL)
		return -1;
	for (i = 0; i < 3; i++) {
		err_rec e;

		if (fn->same[i] != i)
			f[i] = f[fn->same[i]];
		else if (fn->fn[i] >= 0 &&
		    cal_call(st, fn->fn[i], args, 4, &f[i], &e) != ERR_OK)
			return func_failure(t, m, &e);
	}
	return 0;
}

int
rt_func_coef(rt_thread *t, const rt_mat *m, int shadow, int which,
	double c[3])
{
	cal_state *st = state_of(t, m, shadow);
	const struct rt_func *fn = m->func;
	int i;

	c[0] = c[1] = c[2] = 0;
	if (st == NULL)
		return -1;
	for (i = 0; i < 3; i++) {
		int h = fn->coef[3 * which + i];
		err_rec e;

		if (h >= 0 && cal_eval_var(st, h, &c[i], &e) != ERR_OK) {
			c[0] = c[1] = c[2] = 0;
			return func_failure(t, m, &e);
		}
	}
	return 0;
}

int
rt_func_values(rt_thread *t, const rt_mat *m, const rt_func_ray *r,
	double v[3])
{
	const struct rt_func *fn = m->func;
	cal_state *st;
	int i;

	v[0] = v[1] = v[2] = 0;
	if (rt_func_set_ray(t, m, 0, r) != 0 || (st = state_of(t, m, 0)) == NULL)
		return -1;
	for (i = 0; i < 3; i++) {
		err_rec e;

		if (fn->coef[i] >= 0 &&
		    cal_eval_var(st, fn->coef[i], &v[i], &e) != ERR_OK) {
			v[0] = v[1] = v[2] = 0;
			return func_failure(t, m, &e);
		}
	}
	return 0;
}

int
rt_func_vector(rt_thread *t, const rt_mat *m, const rt_func_ray *r,
	vec3 *out)
{
	double v[3];
	int rc = rt_func_values(t, m, r, v);

	*out = v3(v[0], v[1], v[2]);
	if (rc == 0 && m->func->has_xf)
		*out = rt_xf_dir(&m->func->xf, *out);
	return rc;
}

int
rt_func_transmits(const rt_mat *m)
{
	const struct rt_func *f = m->func;

	return f != NULL && (f->coef[3] >= 0 || f->coef[4] >= 0 ||
		f->coef[5] >= 0);
}

int
rt_func_data_colour(rt_thread *t, const rt_mat *m, const rt_func_ray *r,
	double c[3])
{
	const struct rt_func *fn = m->func;
	double pt[RT_DATA_MAXDIM], val[3], out[3];
	cal_state *st;
	int i, n = m->kind == RT_BRIGHTDATA ? 1 : 3;

	if (rt_func_set_ray(t, m, 0, r) != 0 || (st = state_of(t, m, 0)) == NULL)
		return -1;
	for (i = 0; i < fn->ncoord; i++) {
		err_rec e;

		pt[i] = 0;
		if (fn->coef[i] >= 0 &&
		    cal_eval_var(st, fn->coef[i], &pt[i], &e) != ERR_OK)
			return func_failure(t, m, &e);
	}
	if (m->kind == RT_COLORPICT) {
		double x = pt[0];       /* the picture runs up, then across */

		pt[0] = pt[1];
		pt[1] = x;
	}
	for (i = 0; i < n; i++) {
		const rt_data *d = fn->data[i];

		val[i] = d != NULL ? rt_data_value(d, pt) : val[0];
	}
	for (i = 0; i < n; i++) {
		err_rec e;

		if (cal_call(st, fn->fn[i], fn->fn_nargs[i] == 1 ? &val[i] : val,
			fn->fn_nargs[i], &out[i], &e) != ERR_OK)
			return func_failure(t, m, &e);
	}
	for (i = 0; i < 3; i++)
		c[i] = out[i < n ? i : 0];
	return 0;
}
