/* The plan of a fit of multi-angle readings (see flop_plan.h). */
#include "flop_plan.h"

#include <fnmatch.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "base/parse.h"
#include "radout/radw.h"

void
flop_plan_init(flop_plan *p)
{
	memset(p, 0, sizeof *p);
	p->kinds[0] = FLOP_PCHIP;
	p->kinds[1] = FLOP_QUAD;
	p->nkinds = 2;
	p->clamp = FLOP_CLAMP_HOLD;
	p->white = "d65/2";
	p->primaries = "srgb";
	p->norm = FLOP_NORM_WHITE;     /* the paper's */
	p->coat = FLOP_COAT_NONE;
	p->ior = 1.5;
	p->ss = COAT_SS_THROUGH;
	flop_plan_output(p, FLOP_OUT_TABLE);
}

/* e's message after "what: " when rc is not ERR_OK */
static int
named(int rc, const char *what, err_rec *e)
{
	if (rc != ERR_OK)
		err_prefix(e, "%s", what);
	return rc;
}

int
flop_plan_interp(flop_plan *p, const char *what, const char *list,
	err_rec *e)
{
	enum flop_kind kinds[FLOP_NKINDS];
	int n, rc = flop_kind_list(list, kinds, &n, e);

	if (rc != ERR_OK)
		return named(rc, what, e);
	memcpy(p->kinds, kinds, sizeof kinds);
	p->nkinds = n;
	p->kinds_named = 1;
	return ERR_OK;
}

int
flop_plan_angles(flop_plan *p, const char *what, const char *list,
	err_rec *e)
{
	double a[FLOP_MAX_ANGLES];
	int n, rc;

	if (strcmp(list, "all") == 0) {
		p->nangles = 0;
		return ERR_OK;
	}
	if ((rc = parse_real_list(list, what, -90, 180, a, FLOP_MAX_ANGLES, &n,
	    e)) != ERR_OK)
		return rc;
	if (n < 2)
		return err_set(e, ERR_INPUT, "%s: at least 2 angles are needed",
			what);
	memcpy(p->angles, a, (size_t)n * sizeof *a);
	p->nangles = n;
	return ERR_OK;
}

int
flop_plan_white(flop_plan *p, const char *what, const char *name,
	err_rec *e)
{
	double xyz[3];
	int rc = lab_white_lookup(name, xyz, e);

	if (rc == ERR_OK) {
		p->white = name;
		p->white_named = 1;
	}
	return named(rc, what, e);
}

int
flop_plan_primaries(flop_plan *p, const char *what, const char *name,
	err_rec *e)
{
	const lab_primaries *lp;
	int rc = lab_primaries_lookup(name, &lp, e);

	if (rc == ERR_OK)
		p->primaries = name;
	return named(rc, what, e);
}

int
flop_plan_illums(flop_plan *p, const char *what, const char *list,
	err_rec *e)
{
	int n, rc = parse_real_list(list, what, 0, 90, p->illums + p->nillums,
		FLOP_MAX_ANGLES - p->nillums, &n, e);

	if (rc == ERR_OK)
		p->nillums += n;
	return rc;
}

int
flop_plan_base(flop_plan *p, const char *what, const char *form, err_rec *e)
{
	return named(coat_ss_lookup(form, &p->ss, e), what, e);
}

int
flop_plan_coat(flop_plan *p, const char *what, enum flop_coat form,
	err_rec *e)
{
	if (p->coat != FLOP_COAT_NONE && !(form == FLOP_COAT_MIRROR &&
	    p->coat == FLOP_COAT_MIRROR))
		return err_set(e, ERR_INPUT, "%s: one clear coat only, and one is "
			"given already", what);
	p->coat = form;
	return ERR_OK;
}

int
flop_plan_mirror(flop_plan *p, const char *what, const char *word,
	err_rec *e)
{
	if (strcmp(word, "mirror") != 0)
		return err_set(e, ERR_INPUT, "%s: unknown coat '%s' (known: mirror; "
			"a glossy one by its slope or gloss)", what, word);
	return flop_plan_coat(p, what, FLOP_COAT_MIRROR, e);
}

int
flop_plan_alpha(flop_plan *p, const char *what, const char *text, err_rec *e)
{
	double a;
	int rc = parse_real(text, what, COAT_ALPHA_MIN, COAT_ALPHA_MAX, &a, e);

	if (rc != ERR_OK || (rc = flop_plan_coat(p, what, FLOP_COAT_GLOSSY, e))
	    != ERR_OK)
		return rc;
	p->alpha = a;
	return ERR_OK;
}

int
flop_plan_gloss(flop_plan *p, const char *what, const meter_instrument *ins,
	const char *text, err_rec *e)
{
	double g;
	int rc = parse_real(text, what, 0.01, 2000, &g, e);

	if (rc != ERR_OK || (rc = flop_plan_coat(p, what, FLOP_COAT_GLOSSY, e))
	    != ERR_OK)
		return rc;
	p->gloss = g;
	p->gloss_ins = ins;
	return ERR_OK;
}

int
flop_plan_name(flop_plan *p, const char *what, const char *name, err_rec *e)
{
	int rc = radw_check_word("material name", name, e);

	if (rc != ERR_OK)
		err_prefix(e, "%s", what);
	else
		p->name = name;
	return rc;
}

void
flop_plan_output(flop_plan *p, enum flop_output out)
{
	p->output = out;
	p->energy = out != FLOP_OUT_SUMMARY && out != FLOP_OUT_CURVES;
	if (out == FLOP_OUT_RAD || ((out == FLOP_OUT_CURVES ||
	    out == FLOP_OUT_POLAR) && !p->kinds_named))
		p->nkinds = 1;
}

/* ---- samples ----------------------------------------------------------------- */

int
flop_plan_selects(const flop_plan *p, const flop_sample *s)
{
	int i, in = p->ninclude == 0;

	for (i = 0; i < p->ninclude && !in; i++)
		in = fnmatch(p->include[i], s->name, 0) == 0 ||
			fnmatch(p->include[i], s->panel, 0) == 0;
	for (i = 0; i < p->nexclude && in; i++)
		in = fnmatch(p->exclude[i], s->name, 0) != 0 &&
			fnmatch(p->exclude[i], s->panel, 0) != 0;
	if (in && p->nillums > 0) {
		for (i = 0; i < p->nillums &&
		    fabs(p->illums[i] - s->illumination) > 1e-9; i++)
			;
		in = i < p->nillums;
	}
	return in;
}

int
flop_plan_select(const flop_plan *p, flop_set *set)
{
	int i, n = 0;

	for (i = 0; i < set->n; i++)
		if (flop_plan_selects(p, &set->s[i])) {
			if (n != i)
				set->s[n] = set->s[i];
			n++;
		}
	set->n = n;
	return n;
}

int
flop_plan_resolve_white(flop_plan *p, const flop_set *set,
	enum flop_white_from *how, err_rec *e)
{
	double a[3], b[3];
	err_rec tmp;

	*how = FLOP_WHITE_PLAN;
	if (set->white[0] == '\0')
		return ERR_OK;
	if (p->white_named) {
		err_clear(&tmp);
		if (lab_white_lookup(set->white, a, &tmp) != ERR_OK ||
		    lab_white_lookup(p->white, b, &tmp) != ERR_OK ||
		    a[0] != b[0] || a[2] != b[2])
			*how = FLOP_WHITE_CONTRADICTED;
		return ERR_OK;
	}
	if (lab_white_lookup(set->white, a, e) != ERR_OK)
		return err_set_at(e, ERR_INPUT, set->white_file, set->white_line,
			"the column headers' white %s is not known (known: %s)",
			set->white, lab_white_names());
	/* "(D65)" names no observer: the canonical name says which is used */
	*how = strchr(set->white, '/') != NULL ? FLOP_WHITE_HEADERS :
		FLOP_WHITE_HEADERS_NO_OBSERVER;
	p->white = lab_white_canonical(set->white);
	return ERR_OK;
}

int
flop_plan_resolve_coat(flop_plan *p, err_rec *e)
{
	const meter_instrument *d20 = meter_instrument_find("d523-20");
	int rc;

	if (p->coat == FLOP_COAT_NONE)
		return ERR_OK;
	if (p->coat == FLOP_COAT_GLOSSY && p->gloss_ins != NULL &&
	    (rc = coat_alpha_for_gloss(p->ior, p->gloss_ins, p->gloss, &p->alpha,
	    e)) != ERR_OK)
		return rc;
	return coat_surface_gloss(p->coat == FLOP_COAT_MIRROR ? COAT_MIRROR :
		COAT_GLOSSY, p->ior, p->alpha, d20, &p->coat_gloss, e);
}

/* ---- the fit ------------------------------------------------------------------ */

int
flop_plan_fit(const flop_plan *p, const lab_space *sp, const flop_sample *s,
	enum flop_kind kind, flop_result *r, err_rec *e)
{
	int rc;

	memset(r, 0, sizeof *r);
	r->s = s;
	if ((rc = flop_fit(s, kind, p->clamp, p->nangles ? p->angles : NULL,
	    p->nangles, &r->curve, e)) != ERR_OK)
		return rc;
	/* every positive angle fitted: leave one out; else the others */
	r->loo = p->nangles == 0;
	if (r->loo)
		flop_holdout_loo(s, kind, p->clamp, &r->hold);
	else
		flop_holdout_eval(s, &r->curve, &r->hold);
	if ((rc = flop_sample_index(s, &r->curve, &r->fi, &r->fi_measured, e))
	    != ERR_OK || (rc = flop_base_init(&r->base, &r->curve, sp, p->norm,
	    e)) != ERR_OK || (p->coat != FLOP_COAT_NONE && (rc = coat_init(&r->co,
	    &r->base, p->coat == FLOP_COAT_MIRROR ? COAT_MIRROR : COAT_GLOSSY,
	    p->ior, p->alpha, p->ss, s->illumination, e)) != ERR_OK) ||
	    (p->energy && (rc = coat_conserve(&r->base, p->coat != FLOP_COAT_NONE
	    ? &r->co : NULL, &r->energy, e)) != ERR_OK) ||
	    (rc = coat_split(&r->base, p->coat != FLOP_COAT_NONE ? &r->co : NULL,
	    &r->split, e)) != ERR_OK) {
		if (e->file[0] == '\0')
			snprintf(e->file, sizeof e->file, "%s", s->file), e->line = s->line;
		return rc;
	}
	return ERR_OK;
}

int
flop_plan_run(const flop_plan *p, const flop_set *set, flop_result **out,
	int *n, err_rec *e)
{
	flop_result *r;
	lab_space sp;
	int i, k, rc;

	*out = NULL;
	*n = 0;
	if ((rc = lab_space_init(&sp, p->white, p->primaries, e)) != ERR_OK)
		return rc;
	if ((r = calloc((size_t)set->n * (size_t)p->nkinds + 1, sizeof *r))
	    == NULL)
		return err_set(e, ERR_NOMEM, "out of memory");
	for (i = 0; i < set->n && rc == ERR_OK; i++)
		for (k = 0; k < p->nkinds && rc == ERR_OK; k++)
			rc = flop_plan_fit(p, &sp, &set->s[i], p->kinds[k], &r[(*n)++], e);
	if (rc != ERR_OK) {
		free(r);
		*n = 0;
		return rc;
	}
	*out = r;
	return ERR_OK;
}

int
flop_plan_holdout_angles(const flop_result *r, int nr,
	double out[FLOP_MAX_ANGLES])
{
	int i, j, k, n = 0;

	for (i = 0; i < nr; i++)
		for (j = 0; j < r[i].hold.n; j++) {
			double a = r[i].hold.angle[j];

			for (k = 0; k < n && out[k] != a; k++)
				;
			if (k == n && n < FLOP_MAX_ANGLES)
				out[n++] = a;
		}
	for (i = 1; i < n; i++)
		for (j = i; j > 0 && out[j - 1] > out[j]; j--) {
			double t = out[j];

			out[j] = out[j - 1];
			out[j - 1] = t;
		}
	return n;
}
