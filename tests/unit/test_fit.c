/*
 * Round trips through the fitter: a material's reading on an instrument,
 * given back as the target, must return the material's parameter within
 * the uncertainty the fitter reports (the change that moves the reading
 * by its tolerance), for every model and every instrument, narrow and
 * wide lobes; two-target fits must return both quantities.  Refusals:
 * out of reach (with the specularity the target needs, checked by
 * measuring it), reached twice, on a flat stretch, not a number.
 *
 * Loose tolerances keep this quick; the round trip is then good to the
 * loose tolerance, which is what is asserted.
 */
#include "testutil.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "fit/fit.h"

#define TOL 0.02

typedef struct trip {
	const char *model;
	const char *ins;
	double value;           /* of the model's roughness parameter */
	double lo, hi;          /* search range, 0 0: the default */
} trip;

/* Each instrument with several models; haze, DOI and the haze index are
 * not monotone over the whole range, so they search one branch. */
static const trip trips[] = {
	{ "ward-gmd", "d523-20", 0.004, 0, 0 },
	{ "ward-gmd", "d523-60", 0.08, 0, 0 },
	{ "ward-gmd", "e430-h2", 0.01, 1e-4, 0.03 },
	{ "ward-gmd", "e430-doi", 0.0008, 0, 0 },
	{ "ward", "d523-85", 0.02, 0, 0 },
	{ "ward", "e430-30", 0.006, 0, 0 },
	{ "ward", "e430-20", 0.2, 0.07, 1.0 },
	{ "ward-duer", "d523-60", 0.015, 0, 0 },
	{ "ward-duer", "e430-h5", 0.03, 0.01, 0.05 },
	{ "phong", "d523-20", 2e4, 0, 0 },
	{ "phong", "d523-60", 300.0, 0, 0 },
	{ "phong", "e430-doi", 3e6, 0, 0 },
	{ "phong", "e430-h2", 30.0, 1.0, 200.0 },
	{ "cook-torrance", "d523-85", 0.1, 0, 0 },
	{ "cook-torrance", "e430-30", 0.003, 0, 0 },
	{ "cook-torrance", "d4039", 0.05, 0.02, 1.0 },
	{ "ggx", "d523-20", 0.02, 0, 0 },
	{ "ggx", "e430-20", 0.005, 1e-4, 0.02 },
	{ "ggx", "d4039", 0.3, 0.15, 1.0 },
};

static brdf_inst
material(const char *model)
{
	brdf_inst b;
	err_rec e;

	brdf_inst_init(&b, brdf_find(model));
	assert_non_null(b.model);
	assert_int_equal(brdf_inst_finish(&b, &e), ERR_OK);
	return b;
}

static void
loose(fit_opts *o)
{
	fit_opts_init(o);
	o->tol = TOL;
	o->scan_tol = 0.1;
	o->per_decade = 3.0;
}

/* The target: the reading of b at a tolerance well inside TOL. */
static double
reading_of(const brdf_inst *b, const meter_instrument *ins)
{
	meter_opts mo;
	meter_work w;
	meter_reading r;
	err_rec e;

	meter_opts_init(&mo);
	mo.abs_tol = TOL / 20.0;
	meter_work_init(&w);
	assert_int_equal(meter_read(ins, NULL, b, &mo, &w, &r, &e), ERR_OK);
	meter_work_free(&w);
	assert_int_equal(r.status, CUB_CONVERGED);
	return r.value;
}

static void
test_round_trips(void **state)
{
	size_t i;

	(void)state;
	for (i = 0; i < sizeof trips / sizeof trips[0]; i++) {
		const trip *c = &trips[i];
		brdf_inst truth = material(c->model), start;
		fit_target t;
		fit_opts o;
		fit_result r;
		int which = truth.model->roughness;
		double dv;
		err_rec e;

		assert_int_equal(fit_set(&truth, which, c->value, &e), ERR_OK);
		t.ins = meter_instrument_find(c->ins);
		assert_non_null(t.ins);
		t.value = reading_of(&truth, t.ins);
		/* start from the default parameter, not the answer */
		start = material(c->model);
		loose(&o);
		if (c->hi > 0.0) {
			o.lo[0] = c->lo;
			o.hi[0] = c->hi;
		}
		err_clear(&e);
		if (fit_solve(&start, &t, 1, &which, &o, &r, &e) != ERR_OK)
			fail_msg("%s %s %g: %s", c->model, c->ins, c->value, e.msg);
		dv = fabs(r.value[0] - c->value);
		/* the reading meets the target, and the parameter is within the
		 * resolution of a reading good to TOL (target error included) */
		assert_true(fabs(r.reading[0].value - t.value) <=
			0.5 * TOL + 2.0 * r.reading[0].err);
		if (!(dv <= r.uncert[0] && r.uncert[0] < 0.1 * c->value))
			fail_msg("%s %s: %g for %g (uncertainty %g)", c->model, c->ins,
				r.value[0], c->value, r.uncert[0]);
		assert_true(r.value[0] == fit_get(&r.material, which));
		assert_true(r.evals > 0 && r.readings > 0);
	}
}

typedef struct trip2 {
	const char *model;
	const char *ins[2];
	const char *q[2];       /* free quantities */
	double v[2];
} trip2;

static const trip2 trips2[] = {
	/* a haze tile: 20 deg gloss with 20 deg haze */
	{ "ward-gmd", { "d523-20", "e430-20" }, { "spec", "alpha_x" },
	  { 0.4, 0.03 } },
	{ "phong", { "d523-20", "d523-60" }, { "spec", "exponent" },
	  { 0.08, 800.0 } },
	{ "ggx", { "d523-60", "d523-20" }, { "spec", "alpha" },
	  { 0.7, 0.02 } },
	{ "ward", { "d523-20", "d523-60" }, { "spec", "alpha_x" },
	  { 0.2, 0.03 } },
};

static void
test_two_targets(void **state)
{
	size_t i;

	(void)state;
	for (i = 0; i < sizeof trips2 / sizeof trips2[0]; i++) {
		const trip2 *c = &trips2[i];
		brdf_inst truth = material(c->model), start = truth;
		fit_target t[2];
		int which[2], k;
		fit_opts o;
		fit_result r;
		err_rec e;

		for (k = 0; k < 2; k++) {
			assert_int_equal(fit_quantity_find(truth.model, c->q[k],
				&which[k], &e), ERR_OK);
			assert_int_equal(fit_set(&truth, which[k], c->v[k], &e),
				ERR_OK);
		}
		for (k = 0; k < 2; k++) {
			t[k].ins = meter_instrument_find(c->ins[k]);
			t[k].value = reading_of(&truth, t[k].ins);
		}
		loose(&o);
		err_clear(&e);
		if (fit_solve(&start, t, 2, which, &o, &r, &e) != ERR_OK)
			fail_msg("%s: %s", c->model, e.msg);
		for (k = 0; k < 2; k++) {
			double dv = fabs(r.value[k] - c->v[k]);

			assert_true(fabs(r.reading[k].value - t[k].value) <=
				0.5 * TOL + 2.0 * r.reading[k].err);
			if (!(dv <= r.uncert[k] && r.uncert[k] < 0.05 * c->v[k]))
				fail_msg("%s %s: %g for %g (uncertainty %g)", c->model,
					c->q[k], r.value[k], c->v[k], r.uncert[k]);
		}
	}
}

/* Cross-model equivalence: Phong matching Ward-GMD's 60 deg gloss reads
 * the same there, and the exponent is near the narrow-lobe equivalence
 * N ~ 1/(2 alpha^2) only in order of magnitude (the lobes differ). */
static void
test_like(void **state)
{
	const meter_instrument *ins[1] = { meter_instrument_find("d523-60") };
	brdf_inst ref = material("ward-gmd"), ph = material("phong");
	meter_reading rr;
	fit_target t;
	fit_opts o;
	fit_result r;
	int which = 0;
	err_rec e;

	(void)state;
	assert_int_equal(fit_set(&ref, 0, 0.05, &e), ERR_OK);
	loose(&o);
	assert_int_equal(fit_targets_like(&ref, ins, 1, &o, &t, &rr, &e), ERR_OK);
	assert_close(t.value, rr.value, 0, 0);
	assert_int_equal(fit_solve(&ph, &t, 1, &which, &o, &r, &e), ERR_OK);
	assert_true(fabs(r.reading[0].value - t.value) <= TOL);
	assert_true(r.value[0] > 0.1 / (2 * 0.05 * 0.05) &&
		r.value[0] < 10.0 / (2 * 0.05 * 0.05));
}

static void
test_out_of_reach(void **state)
{
	const meter_instrument *g20 = meter_instrument_find("d523-20");
	brdf_inst b = material("ward-gmd");
	fit_target t = { g20, 95.0 };
	fit_opts o;
	fit_result r;
	int which = 0;
	double need;
	const char *p;
	err_rec e;

	(void)state;
	b.spec = 0.04;
	loose(&o);
	err_clear(&e);
	assert_int_equal(fit_solve(&b, &t, 1, &which, &o, &r, &e), ERR_INPUT);
	p = strstr(e.msg, "needs specularity >= ");
	if (p == NULL)
		fail_msg("%s", e.msg);
	assert_non_null(strstr(e.msg, "20 deg specular gloss 95"));
	assert_non_null(strstr(e.msg, "alpha_x from "));
	assert_int_equal(sscanf(p, "needs specularity >= %lf", &need), 1);
	/* with that specularity the narrowest lobe reads the target */
	{
		double lo, hi;

		assert_int_equal(fit_default_range(&b, 0, &lo, &hi, &e), ERR_OK);
		b.spec = need;
		assert_int_equal(fit_set(&b, 0, lo, &e), ERR_OK);
		assert_close(reading_of(&b, g20), 95.0, 0.1, 0);
	}
	/* a gloss below what the diffuse part gives */
	b = material("ward-gmd");
	t.value = 0.1;
	assert_int_equal(fit_solve(&b, &t, 1, &which, &o, &r, &e), ERR_INPUT);
	assert_non_null(strstr(e.msg, "with any specularity"));
	/* two targets: haze beyond what any specularity gives at 20 deg
	 * gloss 100 */
	{
		fit_target t2[2] = { { g20, 100.0 },
			{ meter_instrument_find("e430-20"), 150.0 } };
		int w2[2] = { FIT_SPEC, 0 };

		assert_int_equal(fit_solve(&b, t2, 2, w2, &o, &r, &e), ERR_INPUT);
		assert_non_null(strstr(e.msg, "is out of reach for ward-gmd with "
			"20 deg specular gloss held at 100"));
	}
}

static void
test_ambiguous_and_flat(void **state)
{
	brdf_inst b = material("ward-gmd");
	fit_target t = { meter_instrument_find("e430-h2"), 1.5 };
	fit_opts o;
	fit_result r;
	int which = 0;
	err_rec e;

	(void)state;
	loose(&o);
	err_clear(&e);
	/* haze rises and falls with the roughness */
	assert_int_equal(fit_solve(&b, &t, 1, &which, &o, &r, &e), ERR_INPUT);
	assert_non_null(strstr(e.msg, "reached at more than one alpha_x"));
	/* 20 deg gloss at its smooth limit: no roughness resolves it */
	t.ins = meter_instrument_find("d523-20");
	assert_int_equal(fit_set(&b, 0, 1e-4, &e), ERR_OK);
	t.value = reading_of(&b, t.ins);
	b = material("ward-gmd");
	assert_int_equal(fit_solve(&b, &t, 1, &which, &o, &r, &e), ERR_INPUT);
	if (strstr(e.msg, "does not change with alpha_x") == NULL &&
	    strstr(e.msg, "hardly changes with alpha_x") == NULL &&
	    strstr(e.msg, "out of reach") == NULL)
		fail_msg("%s", e.msg);
	/* just below the limit: a root, but one the reading cannot pin down
	 * (0.01 GU there spans more than a factor e of alpha) */
	t.value -= 0.001;
	o.tol = 0.01;
	assert_int_equal(fit_solve(&b, &t, 1, &which, &o, &r, &e), ERR_INPUT);
	if (strstr(e.msg, "hardly changes with alpha_x") == NULL &&
	    strstr(e.msg, "does not change with alpha_x") == NULL)
		fail_msg("%s", e.msg);
}

/*
 * Cook-Torrance's 85 deg gloss rises with the index to about 1.9 and then
 * falls, as the unpolarised Fresnel reflectance at 85 deg does (by hand:
 * F(1.567) = 0.619 but F(4) = 0.568).  Scanned at its ends only,
 * [1.3, 2.6] looks like one rising
 * step that crosses 95; the first interpolated reading lands beyond the
 * peak, above the right end, and must be caught.
 */
static void
test_hidden_turn(void **state)
{
	brdf_inst b = material("cook-torrance");
	fit_target t = { meter_instrument_find("d523-85"), 95.0 };
	fit_opts o;
	fit_result r;
	int which = 1;
	err_rec e;

	(void)state;
	assert_int_equal(fit_set(&b, 0, 1e-3, &e), ERR_OK);
	loose(&o);
	o.linear_points = 2;
	o.lo[0] = 1.3;
	o.hi[0] = 2.6;
	err_clear(&e);
	assert_int_equal(fit_solve(&b, &t, 1, &which, &o, &r, &e), ERR_INPUT);
	if (strstr(e.msg, "the reading is not monotone in ior") == NULL)
		fail_msg("%s", e.msg);
	/* scanned properly, the rising side alone is fine */
	o.linear_points = 5;
	o.hi[0] = 1.8;
	assert_int_equal(fit_solve(&b, &t, 1, &which, &o, &r, &e), ERR_OK);
	assert_true(fabs(r.reading[0].value - 95.0) <= TOL);
}

static void
test_bad_problems(void **state)
{
	brdf_inst b = material("ward-gmd"), lam = material("lambert");
	fit_target t = { meter_instrument_find("d523-60"), NAN };
	fit_target t2[2] = { { meter_instrument_find("d523-60"), 10 },
		{ meter_instrument_find("d523-20"), 5 } };
	int which = 0, w2[2] = { 0, 0 };
	fit_opts o;
	fit_result r;
	err_rec e;

	(void)state;
	loose(&o);
	err_clear(&e);
	assert_int_equal(fit_solve(&b, &t, 1, &which, &o, &r, &e), ERR_INPUT);
	assert_non_null(strstr(e.msg, "not a number"));
	t.value = 10.0;
	t.ins = NULL;
	assert_int_equal(fit_solve(&b, &t, 1, &which, &o, &r, &e), ERR_INPUT);
	t.ins = meter_instrument_find("d523-60");
	assert_int_equal(fit_solve(&lam, &t, 1, &which, &o, &r, &e), ERR_INPUT);
	assert_int_equal(fit_solve(&b, t2, 2, w2, &o, &r, &e), ERR_INPUT);
	assert_int_equal(fit_solve(&b, t2, 3, w2, &o, &r, &e), ERR_INPUT);
	o.lo[0] = 0.5;
	o.hi[0] = 0.1;
	assert_int_equal(fit_solve(&b, &t, 1, &which, &o, &r, &e), ERR_INPUT);
	o.lo[0] = 1e-3;
	o.hi[0] = 3.0;
	assert_int_equal(fit_solve(&b, &t, 1, &which, &o, &r, &e), ERR_INPUT);
	assert_non_null(strstr(e.msg, "leaves its range"));
	assert_int_equal(fit_quantity_find(b.model, "rough", &which, &e), ERR_OK);
	assert_int_equal(which, 0);
	assert_int_equal(fit_quantity_find(b.model, "spec", &which, &e), ERR_OK);
	assert_int_equal(which, FIT_SPEC);
	assert_int_equal(fit_quantity_find(b.model, "exponent", &which, &e),
		ERR_INPUT);
}

/* The default ranges bracket lobe widths 3e-5 to 1.5 rad. */
static void
test_default_ranges(void **state)
{
	static const char *const models[] = { "phong", "ward", "ward-gmd",
		"cook-torrance", "ggx" };
	size_t i;

	(void)state;
	for (i = 0; i < sizeof models / sizeof models[0]; i++) {
		brdf_inst b = material(models[i]), c;
		int k = b.model->roughness;
		double lo, hi, w_lo, w_hi;
		err_rec e;

		assert_int_equal(fit_default_range(&b, k, &lo, &hi, &e), ERR_OK);
		c = b;
		assert_int_equal(fit_set(&c, k, lo, &e), ERR_OK);
		w_lo = c.model->width(c.p);
		assert_int_equal(fit_set(&c, k, hi, &e), ERR_OK);
		w_hi = c.model->width(c.p);
		/* clipped by the parameter's own range where it is narrower */
		if (b.model->roughness_up > 0) {
			assert_close(w_lo, 3e-5, 0, 1e-6);
			assert_true(w_hi <= 1.5 * (1 + 1e-6));
		} else {
			assert_close(w_lo, 1.5, 0, 1e-6);
			assert_true(w_hi >= 3e-5 * (1 - 1e-6));
		}
	}
}

/* A fit with the exhaustive reference path and with the default. */
static int
both(const brdf_inst *b, const fit_target *t, int n, const int *which,
	const fit_opts *o, fit_result *fast, fit_result *slow, err_rec *ef,
	err_rec *es)
{
	fit_opts x = *o;
	int rf, rs;

	err_clear(ef);
	err_clear(es);
	rf = fit_solve(b, t, n, which, o, fast, ef);
	x.exhaustive = 1;
	rs = fit_solve(b, t, n, which, &x, slow, es);
	assert_int_equal(rf, rs);
	return rf;
}

/*
 * The default (coarse readings first, the flat narrow end claimed, the
 * specularity solved directly, a warm start) against the exhaustive path
 * (every scan point at the scan tolerance, the specularity searched, all
 * Brent readings final): the same answers within their uncertainties for
 * fewer evaluations, and the meter's reading at the answer on target.
 */
static void
test_exhaustive_agrees(void **state)
{
	static const struct {
		const char *model;
		double spec;
		const char *ins[2];
		double value[2];
		const char *q[2];
	} cases[] = {
		{ "ward-gmd", 0.05, { "d523-20", NULL }, { 80, 0 },
		  { "rough", NULL } },
		{ "phong", 0.05, { "d523-60", NULL }, { 21.64, 0 },
		  { "rough", NULL } },
		{ "ggx", 1.0, { "e430-30", NULL }, { 40, 0 }, { "rough", NULL } },
		{ "ward-gmd", 0.05, { "d523-60", NULL }, { 30, 0 },
		  { "spec", NULL } },
		{ "ward-gmd", 0.05, { "d523-20", "e430-20" }, { 100, 60 },
		  { "spec", "rough" } },
		{ "phong", 0.05, { "d523-20", "d523-60" }, { 40, 70 },
		  { "spec", "rough" } },
	};
	size_t i;

	(void)state;
	for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
		brdf_inst b = material(cases[i].model);
		fit_target t[2];
		int which[2], n = cases[i].ins[1] != NULL ? 2 : 1, k;
		fit_opts o;
		fit_result fast, slow;
		err_rec ef, es;

		b.spec = cases[i].spec;
		for (k = 0; k < n; k++) {
			t[k].ins = meter_instrument_find(cases[i].ins[k]);
			t[k].value = cases[i].value[k];
			assert_int_equal(fit_quantity_find(b.model, cases[i].q[k],
				&which[k], &ef), ERR_OK);
		}
		loose(&o);
		if (both(&b, t, n, which, &o, &fast, &slow, &ef, &es) != ERR_OK)
			fail_msg("%s: %s / %s", cases[i].model, ef.msg, es.msg);
		for (k = 0; k < n; k++) {
			double d = fabs(fast.value[k] - slow.value[k]);

			if (!(d <= fast.uncert[k] + slow.uncert[k]))
				fail_msg("case %zu %s: %.9g against %.9g (+- %g, %g)",
					i, cases[i].q[k], fast.value[k], slow.value[k],
					fast.uncert[k], slow.uncert[k]);
			/* the uncertainties agree in size */
			assert_true(fast.uncert[k] < 2.0 * slow.uncert[k] &&
				slow.uncert[k] < 2.0 * fast.uncert[k]);
			/* the meter, asked afresh, reads the target there */
			assert_close(reading_of(&fast.material, t[k].ins),
				t[k].value, 0.5 * TOL + TOL / 20.0, 0);
		}
		if (!(fast.evals < slow.evals))
			fail_msg("case %zu: %ld evaluations, exhaustively %ld", i,
				fast.evals, slow.evals);
	}
}

/* Both paths refuse what the readings do not determine, for the same
 * reason. */
static void
test_exhaustive_refusals(void **state)
{
	static const struct {
		const char *ins;
		double spec, value;
		const char *why[2];     /* either */
	} cases[] = {
		{ "d523-20", 0.04, 95, { "needs specularity >= ", NULL } },
		{ "e430-h2", 0.05, 1.5, { "reached at more than one", NULL } },
		{ "d523-20", 0.05, 102.4476, { "does not change with alpha_x",
		  "hardly changes with alpha_x" } },
		{ "d523-20", 0.05, 0.1, { "with any specularity", NULL } },
	};
	size_t i;

	(void)state;
	for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
		brdf_inst b = material("ward-gmd");
		fit_target t = { meter_instrument_find(cases[i].ins),
			cases[i].value };
		int which = 0, k;
		fit_opts o;
		fit_result fast, slow;
		err_rec ef, es;

		b.spec = cases[i].spec;
		loose(&o);
		assert_int_equal(both(&b, &t, 1, &which, &o, &fast, &slow, &ef,
			&es), ERR_INPUT);
		for (k = 0; k < 2; k++) {
			const char *msg = k == 0 ? ef.msg : es.msg;

			if (strstr(msg, cases[i].why[0]) == NULL &&
			    (cases[i].why[1] == NULL ||
			    strstr(msg, cases[i].why[1]) == NULL))
				fail_msg("case %zu (%s): %s", i, k == 0 ? "default" :
					"exhaustive", msg);
		}
	}
	/* the specularity, solved directly or searched: a gloss beyond any */
	{
		brdf_inst b = material("ward-gmd");
		fit_target t = { meter_instrument_find("d523-20"), 2000.0 };
		int which = FIT_SPEC;
		fit_opts o;
		fit_result fast, slow;
		err_rec ef, es;

		loose(&o);
		assert_int_equal(both(&b, &t, 1, &which, &o, &fast, &slow, &ef,
			&es), ERR_INPUT);
		if (strstr(ef.msg, "out of reach for ward-gmd") == NULL ||
		    strstr(es.msg, "out of reach for ward-gmd") == NULL)
			fail_msg("%s / %s", ef.msg, es.msg);
	}
}

/*
 * What the default path assumes, checked on the meter: a reading is
 * affine in the specularity (three readings on a line within their
 * errors), and once a lobe is finer than the instrument's geometry (the
 * margin between the source's image and the receptor's edges, the gap to
 * the side receptors) its reading changes monotonically as it narrows,
 * so readings between two such lie between them.
 */
static double
finest(const meter_instrument *m)
{
	double a = fmin(fabs(m->geom.src[0] - m->geom.rec[0]),
		fabs(m->geom.src[1] - m->geom.rec[1])) / 2.0;

	if (m->offset > 0.0)
		a = fmin(a, fabs(m->offset - (m->geom.src[0] + m->geom.rec[0]) /
			2.0));
	return a * NUM_PI / 180.0;
}

static void
test_assumptions(void **state)
{
	static const char *const ins[] = { "d523-20", "d523-60", "e430-20",
		"e430-30", "e430-h2", "e430-doi" };
	static const char *const models[] = { "ward-gmd", "phong", "ggx" };
	meter_opts mo;
	meter_work w;
	meter_reading r[3];
	size_t i, j;
	int k;
	err_rec e;

	(void)state;
	meter_opts_init(&mo);
	mo.abs_tol = 1e-3;
	meter_work_init(&w);
	for (i = 0; i < 4; i++) {
		brdf_inst b = material("ward-gmd");
		const meter_instrument *m = meter_instrument_find(ins[i]);

		assert_int_equal(fit_set(&b, 0, 0.02, &e), ERR_OK);
		for (k = 0; k < 3; k++) {
			b.spec = 0.5 * k;
			assert_int_equal(meter_read(m, NULL, &b, &mo, &w, &r[k], &e),
				ERR_OK);
		}
		assert_close(r[1].value, 0.5 * (r[0].value + r[2].value),
			r[0].err + r[1].err + r[2].err, 0);
	}
	for (j = 0; j < sizeof models / sizeof models[0]; j++) {
		for (i = 0; i < sizeof ins / sizeof ins[0]; i++) {
			const meter_instrument *m = meter_instrument_find(ins[i]);
			brdf_inst b = material(models[j]);
			int q = b.model->roughness, dir = 0, n;
			double lo, hi, prev = NUM_NAN, perr = 0.0;

			assert_int_equal(fit_default_range(&b, q, &lo, &hi, &e), ERR_OK);
			for (n = 0; n <= 24; n++) {
				double p = lo * pow(hi / lo, n / 24.0), d;
				meter_reading rd;

				assert_int_equal(fit_set(&b, q, p, &e), ERR_OK);
				if (!(b.model->width(b.p) <= finest(m)))
					continue;
				assert_int_equal(meter_read(m, NULL, &b, &mo, &w, &rd, &e),
					ERR_OK);
				if (rd.status != METER_CONVERGED)
					continue;
				d = rd.value - prev;
				if (fabs(d) > 2.0 * (rd.err + perr)) {
					if (dir != 0 && (d > 0) != (dir > 0))
						fail_msg("%s %s: not monotone at %s = %g",
							models[j], ins[i], b.model->params[q].name, p);
					dir = d > 0 ? 1 : -1;
				}
				prev = rd.value;
				perr = rd.err;
			}
		}
	}
	meter_work_free(&w);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_default_ranges),
		cmocka_unit_test(test_round_trips),
		cmocka_unit_test(test_two_targets),
		cmocka_unit_test(test_like),
		cmocka_unit_test(test_out_of_reach),
		cmocka_unit_test(test_ambiguous_and_flat),
		cmocka_unit_test(test_hidden_turn),
		cmocka_unit_test(test_bad_problems),
		cmocka_unit_test(test_exhaustive_agrees),
		cmocka_unit_test(test_exhaustive_refusals),
		cmocka_unit_test(test_assumptions),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
