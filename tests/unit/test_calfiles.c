/*
 * The shipped cal/ functions against the C models.  For every model the
 * fitter writes as plasfunc or metfunc, the material text of
 * radw_brdf_material is read back; the .cal file it names is loaded by the
 * project's own evaluator (src/cal); the ray variables are bound as a
 * renderer binds them (D toward the surface, so the view is -D; N and the
 * perturbed normal NxP..; Rdot, RdotP = -D.N); the material's reals are
 * its arguments; and the function, called as f(lx, ly, lz, omega) toward
 * the light, must equal the model's lobe in 1/sr -- and, composed the way
 * Radiance composes plasfunc and metfunc, the full BRDF -- to 1e-6, over
 * frames that are not the local one and directions near and far from the
 * mirror direction.
 *
 * ward-gmd is written as Radiance's plastic (plastic2 when anisotropic):
 * its reals are checked and the highlight formula of Radiance's code
 * (radiance.md section 2, with h = l + v unnormalised) is compared with
 * the C model, as is ward.cal's ward_gmd.
 */
#include "testutil.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/num.h"
#include "cal/cal.h"
#include "fit/fit.h"
#include "radout/radw.h"
#include "testutil_rad.h"

#define REL 1e-6
/* cal files clamp exponents at -700 where C underflows to 0 */
#define ABS 1e-250

typedef struct frame {
	vec3 t, b, n;           /* tangent (alpha_x axis), bitangent, normal */
} frame;

static vec3
to_world(const frame *f, vec3 d)
{
	return v3_add(v3_add(v3_scale(f->t, d.x), v3_scale(f->b, d.y)),
		v3_scale(f->n, d.z));
}

static frame
frame_of(vec3 n, vec3 hint)
{
	frame f;

	v3_normalize(&n);
	f.n = n;
	f.t = v3_sub(hint, v3_scale(n, v3_dot(hint, n)));
	v3_normalize(&f.t);
	f.b = v3_cross(f.n, f.t);
	return f;
}

/* Light and view directions in the local frame: a coarse grid of pairs,
 * and views near the mirror of each light at multiples of the lobe width. */
#define MAX_PAIRS 2048
typedef struct pair_set {
	vec3 l[MAX_PAIRS], v[MAX_PAIRS];
	int n;
} pair_set;

static void
add_pair(pair_set *s, vec3 l, vec3 v)
{
	assert_true(s->n < MAX_PAIRS);
	s->l[s->n] = l;
	s->v[s->n] = v;
	s->n++;
}

static void
make_pairs(pair_set *s, double width)
{
	static const double th[] = { 0.0, 12.0, 35.0, 60.0, 84.0, 95.0 };
	static const double ph[] = { 0.0, 50.0, 135.0, 250.0 };
	static const double near[] = { 0.0, 0.4, 1.0, 2.5 };
	size_t i, j, k, q;

	s->n = 0;
	for (i = 0; i < sizeof th / sizeof th[0]; i++)
		for (j = 0; j < sizeof ph / sizeof ph[0]; j++)
			for (k = 0; k < sizeof th / sizeof th[0]; k++)
				for (q = 0; q < sizeof ph / sizeof ph[0]; q += 2)
					add_pair(s, dir_polar(th[i], ph[j]),
						dir_polar(th[k], ph[q] + 20.0));
	for (i = 0; i + 1 < sizeof th / sizeof th[0]; i++)
		for (k = 0; k < sizeof near / sizeof near[0]; k++)
			for (q = 0; q < 3; q++) {
				vec3 l = dir_polar(th[i], 30.0), m = v3(-l.x, -l.y, l.z);
				vec3 e1 = v3_cross(m, v3(0.0, 0.0, 1.0)), e2, v;
				double psi = 2.0 * NUM_PI * (double)q / 3.0;

				if (v3_normalize(&e1) != 0)
					e1 = v3(1.0, 0.0, 0.0);
				e2 = v3_cross(m, e1);
				v = v3_add(m, v3_scale(v3_add(v3_scale(e1, cos(psi)),
					v3_scale(e2, sin(psi))), near[k] * width));
				v3_normalize(&v);
				if (v.z > 0.0)
					add_pair(s, l, v);
			}
}

/* Ray variables of the cal module bound for one (world) view. */
typedef struct binding {
	int d[3], n[3], np[3], rdot, rdotp;
} binding;

static void
bind_lookup(cal_prog *p, binding *b)
{
	static const char *const dn[3] = { "Dx", "Dy", "Dz" };
	static const char *const nn[3] = { "Nx", "Ny", "Nz" };
	static const char *const pn[3] = { "NxP", "NyP", "NzP" };
	err_rec e;
	int k;

	for (k = 0; k < 3; k++) {
		assert_true((b->d[k] = cal_prog_external(p, dn[k], &e)) >= 0);
		assert_true((b->n[k] = cal_prog_external(p, nn[k], &e)) >= 0);
		assert_true((b->np[k] = cal_prog_external(p, pn[k], &e)) >= 0);
	}
	assert_true((b->rdot = cal_prog_external(p, "Rdot", &e)) >= 0);
	assert_true((b->rdotp = cal_prog_external(p, "RdotP", &e)) >= 0);
}

static void
bind_ray(cal_state *st, const binding *b, vec3 view, vec3 normal)
{
	double d[3] = { -view.x, -view.y, -view.z };
	double n[3] = { normal.x, normal.y, normal.z };
	int k;

	cal_state_new_ray(st);
	for (k = 0; k < 3; k++) {
		cal_state_set(st, b->d[k], d[k]);
		cal_state_set(st, b->n[k], n[k]);
		cal_state_set(st, b->np[k], n[k]);
	}
	cal_state_set(st, b->rdot, v3_dot(view, normal));
	cal_state_set(st, b->rdotp, v3_dot(view, normal));
}

typedef struct model_case {
	const char *model;
	double p[2];            /* p[1] NaN: the default (same as / ior) */
	int metal;
} model_case;

static const model_case cases[] = {
	{ "phong", { 1.0, NAN }, 0 },
	{ "phong", { 60.0, NAN }, 1 },
	{ "phong", { 4000.0, NAN }, 0 },
	{ "phong", { 1e6, NAN }, 0 },
	{ "ward", { 0.005, NAN }, 0 },
	{ "ward", { 0.08, NAN }, 1 },
	{ "ward", { 0.02, 0.2 }, 0 },
	{ "ward", { 0.3, 0.01 }, 1 },
	{ "ward-duer", { 0.01, NAN }, 0 },
	{ "ward-duer", { 0.2, NAN }, 0 },
	{ "ward-duer", { 0.05, 0.15 }, 1 },
	{ "cook-torrance", { 0.01, NAN }, 0 },
	{ "cook-torrance", { 0.1, 2.2 }, 1 },
	{ "cook-torrance", { 0.5, 1.3 }, 0 },
	{ "ggx", { 0.005, NAN }, 0 },
	{ "ggx", { 0.1, 1.8 }, 1 },
	{ "ggx", { 0.6, NAN }, 0 },
};

static brdf_inst
make_inst(const model_case *c)
{
	const double colour[3] = { 0.8, 0.45, 0.1 };
	brdf_inst b;
	err_rec e;

	brdf_inst_init(&b, brdf_find(c->model));
	assert_non_null(b.model);
	brdf_inst_set(&b, 0, c->p[0]);
	if (!isnan(c->p[1]))
		brdf_inst_set(&b, 1, c->p[1]);
	memcpy(b.colour, colour, sizeof colour);
	b.spec = b.model->has_fresnel ? 0.9 : 0.3;
	b.metal = c->metal;
	err_clear(&e);
	if (brdf_inst_finish(&b, &e) != ERR_OK)
		fail_msg("%s: %s", c->model, e.msg);
	return b;
}

/* The material's text, read back as one primitive. */
static void
written(const brdf_inst *b, const double u[3], trad_prim *p)
{
	char *buf = NULL;
	size_t len = 0;
	FILE *fp = open_memstream(&buf, &len);
	err_rec e;

	assert_non_null(fp);
	err_clear(&e);
	if (radw_brdf_material(fp, b, "m", u, &e) != ERR_OK)
		fail_msg("%s", e.msg);
	assert_int_equal(fclose(fp), 0);
	assert_int_equal(trad_parse(buf, p, 1), 1);
	free(buf);
}

static void
test_functions_match_models(void **state)
{
	static const vec3 normals[] = {
		{ 0.0, 0.0, 1.0 }, { 0.3, -0.5, 0.8 }, { -0.9, 0.2, -0.1 },
	};
	static pair_set pairs;
	size_t c, f;
	long checked = 0, nonzero = 0;

	(void)state;
	for (c = 0; c < sizeof cases / sizeof cases[0]; c++) {
		brdf_inst b = make_inst(&cases[c]);
		trad_prim prim;
		cal_prog *prog;
		cal_state *st;
		binding bind;
		int fn, i, k;
		err_rec e;

		make_pairs(&pairs, b.model->width(b.p));
		for (f = 0; f < sizeof normals / sizeof normals[0]; f++) {
			frame fr = frame_of(normals[f], v3(0.6, 0.7, 0.2));
			/* the tangent is given off the surface: the file must
			 * project it */
			vec3 uh = v3_add(fr.t, v3_scale(fr.n, 0.4));
			const double u[3] = { uh.x, uh.y, uh.z };

			written(&b, u, &prim);
			assert_string_equal(prim.type, b.metal ? "metfunc" :
				"plasfunc");
			assert_int_equal(prim.nstr, 2);
			assert_true(prim.nreal >= 5);
			for (k = 0; k < 3; k++)
				assert_close(prim.real[k], b.colour[k], 0, 1e-12);
			assert_close(prim.real[3], b.spec, 0, 1e-12);

			err_clear(&e);
			prog = cal_prog_new(NULL, &e);
			assert_non_null(prog);
			if (cal_prog_set_path(prog, test_path("cal"), &e) != ERR_OK ||
			    cal_prog_add_ray_vars(prog, &e) != ERR_OK ||
			    cal_prog_load_file(prog, prim.str[1], &e) != ERR_OK ||
			    cal_prog_link(prog, &e) != ERR_OK)
				fail_msg("%s: %s:%ld: %s", cases[c].model, e.file,
					e.line, e.msg);
			fn = cal_prog_function(prog, prim.str[0], 4, &e);
			if (fn < 0)
				fail_msg("%s: %s", prim.str[0], e.msg);
			assert_int_equal(cal_prog_warning_count(prog), 0);
			bind_lookup(prog, &bind);
			st = cal_state_new(prog, &e);
			assert_non_null(st);
			for (i = 0; i < pairs.n; i++) {
				vec3 lw = to_world(&fr, pairs.l[i]);
				vec3 vw = to_world(&fr, pairs.v[i]);
				double args[4] = { lw.x, lw.y, lw.z, 0.01 }, got, rgb[3];
				double want = b.model->lobe(b.p, pairs.l[i], pairs.v[i]);

				bind_ray(st, &bind, vw, fr.n);
				cal_state_set_args(st, prim.real, prim.nreal);
				if (cal_call(st, fn, args, 4, &got, &e) != ERR_OK)
					fail_msg("%s: %s at pair %d", prim.str[0], e.msg, i);
				if (fabs(got - want) > ABS + REL * fmax(fabs(got),
				    fabs(want)))
					fail_msg("%s %s p = %g %g, frame %zu, pair %d: "
						"cal %.17g, C %.17g", prim.str[0], prim.str[1],
						b.p[0], b.p[1], f, i, got, want);
				/* Radiance's composition: C (1 - s)/pi + s f (C) */
				brdf_eval_rgb(&b, pairs.l[i], pairs.v[i], rgb);
				for (k = 0; k < 3; k++) {
					double rad = pairs.l[i].z > 0.0 &&
						pairs.v[i].z > 0.0 ?
						prim.real[k] * (1.0 - prim.real[3]) / NUM_PI +
						prim.real[3] * got *
						(b.metal ? prim.real[k] : 1.0) : 0.0;

					assert_close(rad, rgb[k], ABS, REL);
				}
				checked++;
				nonzero += want > 1e-6;
			}
			cal_state_free(st);
			cal_prog_free(prog);
		}
	}
	/* most pairs near the mirror direction carry a real value */
	assert_true(checked > 5000);
	assert_true(nonzero > checked / 5);
}

/* Radiance's plastic highlight (radiance.md section 2), written from the
 * description: h = l + v unnormalised, n the normal. */
static double
radiance_plastic(double au, double av, vec3 u, vec3 v_axis, vec3 n, vec3 l,
	vec3 v)
{
	vec3 h = v3_add(l, v);
	double hn = v3_dot(h, n), hu = v3_dot(h, u), hv = v3_dot(h, v_axis);

	if (v3_dot(l, n) <= 0.0 || v3_dot(v, n) <= 0.0)
		return 0.0;
	return exp(-(hu * hu / (au * au) + hv * hv / (av * av)) / (hn * hn)) *
		v3_dot(h, h) / (NUM_PI * au * av * hn * hn * hn * hn);
}

static void
test_ward_gmd_is_radiance_plastic(void **state)
{
	static const double alphas[][2] = {
		{ 0.01, 0.01 }, { 0.15, 0.15 }, { 0.02, 0.2 }, { 0.3, 0.05 },
	};
	static pair_set pairs;
	size_t a;

	(void)state;
	for (a = 0; a < sizeof alphas / sizeof alphas[0]; a++) {
		model_case mc = { "ward-gmd", { alphas[a][0], alphas[a][1] }, 0 };
		brdf_inst b = make_inst(&mc);
		int aniso = alphas[a][0] != alphas[a][1], i, fn;
		frame fr = frame_of(v3(0.2, 0.4, 0.9), v3(1.0, 0.0, 0.0));
		const double u[3] = { fr.t.x, fr.t.y, fr.t.z };
		double wargs[9];
		trad_prim prim;
		cal_prog *prog;
		cal_state *st;
		binding bind;
		err_rec e;

		written(&b, u, &prim);
		assert_string_equal(prim.type, aniso ? "plastic2" : "plastic");
		assert_int_equal(prim.nreal, aniso ? 6 : 5);
		assert_close(prim.real[4], alphas[a][0], 0, 1e-12);
		if (aniso) {
			assert_close(prim.real[5], alphas[a][1], 0, 1e-12);
			assert_int_equal(prim.nstr, 4);
			assert_close(strtod(prim.str[0], NULL), u[0], 0, 1e-11);
			assert_close(strtod(prim.str[1], NULL), u[1], 0, 1e-11);
			assert_close(strtod(prim.str[2], NULL), u[2], 0, 1e-11);
		}
		/* ward.cal's ward_gmd with the same parameters as ward */
		memcpy(wargs, prim.real, 4 * sizeof(double));
		wargs[4] = alphas[a][0];
		wargs[5] = alphas[a][1];
		wargs[6] = u[0];
		wargs[7] = u[1];
		wargs[8] = u[2];
		err_clear(&e);
		prog = cal_prog_new(NULL, &e);
		assert_non_null(prog);
		assert_int_equal(cal_prog_set_path(prog, test_path("cal"), &e), ERR_OK);
		assert_int_equal(cal_prog_add_ray_vars(prog, &e), ERR_OK);
		if (cal_prog_load_file(prog, "ward.cal", &e) != ERR_OK ||
		    cal_prog_link(prog, &e) != ERR_OK)
			fail_msg("%s", e.msg);
		assert_true((fn = cal_prog_function(prog, "ward_gmd", 4, &e)) >= 0);
		bind_lookup(prog, &bind);
		st = cal_state_new(prog, &e);
		assert_non_null(st);

		make_pairs(&pairs, b.model->width(b.p));
		for (i = 0; i < pairs.n; i++) {
			vec3 lw = to_world(&fr, pairs.l[i]);
			vec3 vw = to_world(&fr, pairs.v[i]);
			double want = b.model->lobe(b.p, pairs.l[i], pairs.v[i]);
			double rad = radiance_plastic(prim.real[4],
				prim.real[aniso ? 5 : 4], fr.t, fr.b, fr.n, lw, vw);
			double args[4] = { lw.x, lw.y, lw.z, 0.01 }, got;

			assert_close(rad, want, 1e-300, 1e-9);
			bind_ray(st, &bind, vw, fr.n);
			cal_state_set_args(st, wargs, aniso ? 9 : 5);
			assert_int_equal(cal_call(st, fn, args, 4, &got, &e), ERR_OK);
			assert_close(got, want, ABS, REL);
		}
		cal_state_free(st);
		cal_prog_free(prog);
	}
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_functions_match_models),
		cmocka_unit_test(test_ward_gmd_is_radiance_plastic),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
