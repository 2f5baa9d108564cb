/*
 * cal/flop.cal against the library's base-coat BRDF: the .cal formula,
 * evaluated by the cal module with the arguments of flop_cal_args, must
 * give flop_base_eval for every paint, interpolant, normalisation and
 * primaries, over light and view directions in and out of the plane;
 * and the materials coat_write_rad writes (base coat alone, and under
 * each clear coat), read back as text and evaluated the way a renderer
 * binds a ray, must give coat_eval and coat_mirror.
 *
 * Run from the repository root (or with TOP set to it): it reads
 * cal/flop.cal and the shipped paint data.
 */
#include "testutil.h"
#include "testutil_rad.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/err.h"
#include "base/num.h"
#include "cal/cal.h"
#include "colour/coat.h"
#include "colour/flop.h"
#include "colour/lab.h"
#include "meter/meter.h"

/* The shipped paint data. */
static void
read_paints(flop_set *set)
{
	err_rec e;
	FILE *fp = fopen(test_path("tests/data/paints/derived_multiangle_lab.csv"),
		"r");

	assert_non_null(fp);
	err_clear(&e);
	flop_set_init(set);
	assert_int_equal(flop_read(fp, "paints", 0, set, &e), ERR_OK);
	fclose(fp);
}

static void
test_cal_matches_library(void **state)
{
	static const char *const prims[] = { "srgb", "radiance" };
	static const char *const whites[] = { "d65/2", "d65/10" };
	const double fit[3] = { 15, 45, 110 };
	const char *names[] = { "Dx", "Dy", "Dz", "NxP", "NyP", "NzP", "RdotP" };
	int ext[7], fn[3], i, k, kind, norm, p, w, ti, tv, pv, checked = 0;
	cal_prog *prog;
	cal_state *st;
	flop_set set;
	err_rec e;

	(void)state;
	err_clear(&e);
	prog = cal_prog_new(NULL, &e);
	assert_non_null(prog);
	assert_int_equal(cal_prog_add_ray_vars(prog, &e), ERR_OK);
	if (cal_prog_load_file(prog, test_path("cal/flop.cal"), &e) != ERR_OK ||
	    cal_prog_link(prog, &e) != ERR_OK)
		fail_msg("%s:%ld: %s", e.file, e.line, e.msg);
	for (k = 0; k < 3; k++) {
		static const char *const fnames[] = { "flop_r", "flop_g", "flop_b" };

		fn[k] = cal_prog_function(prog, fnames[k], 4, &e);
		assert_true(fn[k] >= 0);
	}
	for (k = 0; k < 7; k++)
		assert_true((ext[k] = cal_prog_external(prog, names[k], &e)) >= 0);
	assert_int_equal(cal_prog_warning_count(prog), 0);
	st = cal_state_new(prog, &e);
	assert_non_null(st);

	read_paints(&set);
	for (i = 0; i < set.n; i++)
		for (kind = 0; kind < FLOP_NKINDS; kind++)
			for (norm = 0; norm < 2; norm++)
				for (p = 0; p < 2; p++)
					for (w = 0; w < 2; w++) {
		lab_space sp;
		flop_curve c;
		flop_base b;
		double args[9 + FLOP_CAL_MAXARGS] = { 0 };
		int nargs;

		assert_int_equal(lab_space_init(&sp, whites[w], prims[p], &e), ERR_OK);
		assert_int_equal(flop_fit(&set.s[i], (enum flop_kind)kind,
			FLOP_CLAMP_HOLD, fit, 3, &c, &e), ERR_OK);
		assert_int_equal(flop_base_init(&b, &c, &sp, (enum flop_norm)norm, &e),
			ERR_OK);
		nargs = flop_cal_args(&b, args + 9);
		cal_state_set_args(st, args, 9 + nargs);
		for (tv = 0; tv < 90; tv += 17)
			for (pv = 0; pv < 360; pv += 60) {
				vec3 v = dir_polar(tv, pv);

				cal_state_set(st, ext[0], -v.x);
				cal_state_set(st, ext[1], -v.y);
				cal_state_set(st, ext[2], -v.z);
				cal_state_set(st, ext[3], 0);
				cal_state_set(st, ext[4], 0);
				cal_state_set(st, ext[5], 1);
				cal_state_set(st, ext[6], v.z);
				for (ti = -10; ti < 100; ti += 13) {
					vec3 l = dir_polar(ti, 180 + 0.37 * ti);
					double rho[3], lv[4] = { l.x, l.y, l.z, 1e-3 };

					flop_base_eval(&b, l, v, rho);
					for (k = 0; k < 3; k++) {
						double r;

						if (cal_call(st, fn[k], lv, 4, &r, &e) != ERR_OK)
							fail_msg("%s: %s", set.s[i].name, e.msg);
						assert_close(r, rho[k], 1e-13, 1e-12);
						checked++;
					}
				}
			}
					}
	assert_true(checked > 10000);
	flop_set_free(&set);
	cal_state_free(st);
	cal_prog_free(prog);
}

/* ---- the material coat_write_rad writes, read back and evaluated --------------- */

/* Rotate the local frame (normal +z) to one with normal n: the material's
 * functions must not assume the normal is +z. */
static vec3
to_world(vec3 d)
{
	/* rotation by 40 degrees about (1, 2, 3)/|..| (Rodrigues) */
	vec3 k = v3(1 / sqrt(14.0), 2 / sqrt(14.0), 3 / sqrt(14.0));
	double c = cos(40 * NUM_DEGREE), s = sin(40 * NUM_DEGREE);

	return v3_add(v3_add(v3_scale(d, c), v3_scale(v3_cross(k, d), s)),
		v3_scale(k, v3_dot(k, d) * (1 - c)));
}

struct rad_eval {
	cal_prog *prog;
	cal_state *st;
	int fn[3], refl[3], ext[7];
};

static void
rad_eval_open(const trad_prim *m, struct rad_eval *r)
{
	static const char *const names[] = { "Dx", "Dy", "Dz", "NxP", "NyP",
		"NzP", "RdotP" };
	char rel[160], text[200], label[16];
	err_rec e;
	int k;

	err_clear(&e);
	assert_string_equal(m->type, "BRTDfunc");
	assert_int_equal(m->nstr, 10);
	r->prog = cal_prog_new(NULL, &e);
	assert_non_null(r->prog);
	assert_int_equal(cal_prog_add_ray_vars(r->prog, &e), ERR_OK);
	snprintf(rel, sizeof rel, "cal/%s", m->str[9]);
	if (cal_prog_load_file(r->prog, test_path(rel), &e) != ERR_OK)
		fail_msg("%s:%ld: %s", e.file, e.line, e.msg);
	/* BRTDfunc's reflection strings are expressions of the ray */
	for (k = 0; k < 3; k++) {
		snprintf(label, sizeof label, "refl%d", k);
		snprintf(text, sizeof text, "%s = %s;", label, m->str[k]);
		assert_int_equal(cal_prog_load_string(r->prog, label, text, &e), ERR_OK);
	}
	assert_int_equal(cal_prog_link(r->prog, &e), ERR_OK);
	for (k = 0; k < 3; k++) {
		snprintf(label, sizeof label, "refl%d", k);
		r->fn[k] = cal_prog_function(r->prog, m->str[6 + k], 4, &e);
		if (r->fn[k] < 0)
			fail_msg("%s: %s", m->str[6 + k], e.msg);
		assert_true((r->refl[k] = cal_prog_variable(r->prog, label, &e)) >= 0);
	}
	for (k = 0; k < 7; k++)
		assert_true((r->ext[k] = cal_prog_external(r->prog, names[k], &e)) >= 0);
	assert_int_equal(cal_prog_warning_count(r->prog), 0);
	r->st = cal_state_new(r->prog, &e);
	assert_non_null(r->st);
	cal_state_set_args(r->st, m->real, m->nreal);
}

static void
rad_eval_close(struct rad_eval *r)
{
	cal_state_free(r->st);
	cal_prog_free(r->prog);
}

/* Bind the ray of view direction v (local frame) as a renderer would. */
static void
rad_eval_ray(struct rad_eval *r, vec3 v)
{
	vec3 vw = to_world(v), n = to_world(v3(0, 0, 1));

	cal_state_set(r->st, r->ext[0], -vw.x);
	cal_state_set(r->st, r->ext[1], -vw.y);
	cal_state_set(r->st, r->ext[2], -vw.z);
	cal_state_set(r->st, r->ext[3], n.x);
	cal_state_set(r->st, r->ext[4], n.y);
	cal_state_set(r->st, r->ext[5], n.z);
	cal_state_set(r->st, r->ext[6], v3_dot(vw, n));
}

static void
test_written_material_matches_library(void **state)
{
	static const int paints[] = { 0, 5, 9, 12, 16 };
	static const double iors[] = { 1.5, 1.567 };
	static const double fit[3] = { 15, 45, 110 };
	flop_set set;
	lab_space sp;
	err_rec e;
	int pi, form, surf, ni, tv, pv, ti, k;
	long checked = 0, mirrors = 0, split = 0, negative = 0;
	coat_split_info si;

	(void)state;
	err_clear(&e);
	read_paints(&set);
	assert_int_equal(lab_space_init(&sp, "d65/10", "radiance", &e), ERR_OK);
	for (pi = 0; pi < 5; pi++)
		for (form = -1; form < 3; form++)
			for (surf = 0; surf < 2; surf++)
				for (ni = 0; ni < 2; ni++) {
		const flop_sample *s = &set.s[paints[pi]];
		trad_prim m;
		struct rad_eval r;
		flop_curve c;
		flop_base b;
		coat co;
		char *text = NULL;
		size_t len = 0;
		FILE *mem;

		if (form < 0 && (surf > 0 || ni > 0))
			continue;       /* the base coat alone, once */
		double nargs[FLOP_CAL_MAXARGS];

		/* the default (the cubic through every positive angle) and a
		 * quadratic through 15/45/110 */
		if (pi % 2 == 0)
			assert_int_equal(flop_fit(s, FLOP_PCHIP, FLOP_CLAMP_HOLD, NULL, 0,
				&c, &e), ERR_OK);
		else
			assert_int_equal(flop_fit(s, FLOP_LNGAMMA, FLOP_CLAMP_HOLD, fit, 3,
				&c, &e), ERR_OK);
		assert_int_equal(flop_base_init(&b, &c, &sp, FLOP_NORM_PEAK, &e),
			ERR_OK);
		if (form >= 0)
			assert_int_equal(coat_init(&co, &b, (enum coat_surface)surf,
				iors[ni], 0.03 + 0.1 * pi, (enum coat_ss)form,
				s->illumination, &e), ERR_OK);
		/* the Lambertian part split off, with a coat as without */
		assert_int_equal(coat_split(&b, form >= 0 ? &co : NULL, &si, &e),
			ERR_OK);
		for (k = 0; k < 3; k++)
			assert_true(b.diffuse[k] > 0);
		split++;
		mem = open_memstream(&text, &len);
		assert_non_null(mem);
		assert_int_equal(coat_write_rad(mem, "paint", &b,
			form >= 0 ? &co : NULL, &e), ERR_OK);
		assert_int_equal(fclose(mem), 0);
		assert_int_equal(trad_parse(text, &m, 1), 1);
		free(text);
		assert_string_equal(m.modifier, "void");
		assert_string_equal(m.id, "paint");
		assert_int_equal(m.nint, 0);
		assert_int_equal(m.nreal, 9 + flop_cal_args(&b, nargs));
		for (k = 0; k < 9; k++)     /* front diffuse: the Lambertian part */
			assert_close(m.real[k], k < 3 ? (form >= 0 ? co.base.diffuse[k]
				: b.diffuse[k]) : 0, 0, 1e-11);
		rad_eval_open(&m, &r);
		for (tv = 1; tv < 90; tv += 11)
			for (pv = 0; pv < 360; pv += 45) {
				vec3 v = dir_polar(tv, pv);

				rad_eval_ray(&r, v);
				for (k = 0; k < 3; k++) {
					double refl, want = form >= 0 ?
						coat_mirror(&co, v.z) : 0;

					if (cal_eval_var(r.st, r.refl[k], &refl, &e) != ERR_OK)
						fail_msg("%s", e.msg);
					assert_close(refl, want, 1e-15, 1e-9);
					mirrors += want > 0;
				}
				for (ti = -20; ti < 90; ti += 7) {
					vec3 l = dir_polar(ti, 170 + 1.7 * ti);
					vec3 lw = to_world(l);
					double rho[3], fn[3], lv[4] = { lw.x, lw.y, lw.z, 1e-3 };

					if (form >= 0)
						coat_eval(&co, l, v, rho);
					else
						flop_base_eval(&b, l, v, rho);
					for (k = 0; k < 3; k++) {
						double got;

						if (cal_call(r.st, r.fn[k], lv, 4, &got, &e) != ERR_OK)
							fail_msg("%s: %s", s->name, e.msg);
						/* the function is the rest of the diffuse part
						 * above the horizon: the sum is the BRDF */
						fn[k] = got;
						if (l.z > 0)
							got += m.real[k] / NUM_PI;
						assert_close(got, rho[k], 1e-12, 1e-6);
						checked++;
					}
					/* BRTDfunc applies the rest only where its
					 * brightness exceeds 1e-6 (else it shows the
					 * diffuse part alone): so it must, up to the
					 * promised angle; channels may be negative */
					if (l.z > 0 && ti <= si.theta && tv <= si.theta) {
						if (!(coat_brightness(fn) > 1e-6))
							fail_msg("%s form %d: rest %g at light %d view "
								"%d/%d", s->name, form, coat_brightness(fn),
								ti, tv, pv);
						negative += fn[0] < 0 || fn[1] < 0 || fn[2] < 0;
					}
				}
			}
		rad_eval_close(&r);
				}
	print_message("written material: %ld values, %ld rests with a negative "
		"channel applied as they are\n", checked, negative);
	assert_true(checked > 100000);
	assert_true(mirrors > 1000);
	assert_true(split > 0);
	flop_set_free(&set);
}


/* ---- energy of the written material -------------------------------------------- */

/*
 * The directional-hemispherical reflectance of a written material for
 * light from incidence theta (local frame, light on the -x side): the
 * BRDF as the renderer computes it for direct light (the functions plus
 * the front diffuse reals over pi), times cos theta_v, integrated over the
 * views through their half vector h (v = 2 (l.h) h - l, dw_v = 4 (l.h)
 * dw_h) in polar coordinates (theta_h, phi_h) about the normal, so that a
 * narrow lobe is round about theta_h = 0 and the horizon is the end
 * theta_max(phi_h) of each inner integral (v.z = R cos(2 theta_h + d) with
 * d = atan2(sin t cos phi_h, cos t)): Gauss-Legendre (4 points) on panels
 * in theta_h, doubling from 0.001 rad to step and then of width step, and
 * the trapezoid rule (exact for trigonometric polynomials) in the
 * periodic phi_h; plus the mirror expression at the mirror view.
 * Independent of coat_albedo, which integrates over the view's cosine and
 * azimuth by adaptive cubature.
 */
static void
written_albedo(struct rad_eval *r, const trad_prim *m, double theta,
	int npsi, double step, double alb[3])
{
	static const double gx[4] = { -0.8611363115940526, -0.3399810435848563,
		0.3399810435848563, 0.8611363115940526 };
	static const double gw[4] = { 0.3478548451374538, 0.6521451548625461,
		0.6521451548625461, 0.3478548451374538 };
	double t = theta * NUM_DEGREE;
	vec3 l = v3(-sin(t), 0, cos(t)), lw = to_world(l);
	vec3 rr = v3(sin(t), 0, cos(t));
	double lv[4] = { lw.x, lw.y, lw.z, 1e-3 };
	err_rec e;
	int k, g, j;

	err_clear(&e);
	rad_eval_ray(r, rr);
	for (k = 0; k < 3; k++) {
		double refl;

		if (cal_eval_var(r->st, r->refl[k], &refl, &e) != ERR_OK)
			fail_msg("%s", e.msg);
		alb[k] = refl;
	}
	for (j = 0; j < npsi; j++) {
		double ps = 2 * NUM_PI * j / npsi, cp = cos(ps), sp = sin(ps);
		double gmax = 0.5 * (NUM_PI / 2 - atan2(sin(t) * cp, cos(t)));
		double a = 0, b = fmin(0.001, gmax);

		for (;;) {
			for (g = 0; g < 4; g++) {
				double gg = 0.5 * (a + b) + 0.5 * (b - a) * gx[g];
				vec3 h = v3(sin(gg) * cp, sin(gg) * sp, cos(gg));
				double lh = v3_dot(l, h);
				vec3 v = v3_sub(v3_scale(h, 2 * lh), l);
				double w = 0.5 * (b - a) * gw[g] * sin(gg) * 2 * NUM_PI / npsi *
					4 * lh;

				if (!(v.z > 0))
					continue;
				rad_eval_ray(r, v);
				for (k = 0; k < 3; k++) {
					double f;

					if (cal_call(r->st, r->fn[k], lv, 4, &f, &e) != ERR_OK)
						fail_msg("%s", e.msg);
					alb[k] += (f + m->real[k] / NUM_PI) * v.z * w;
				}
			}
			if (b >= gmax)
				break;
			a = b;
			b = fmin(b < step ? 2 * b : b + step, gmax);
		}
	}
}

/*
 * Every shipped paint and an L* = 100 white, under the defaults of
 * flopfit (pchip at every positive angle, -norm white, sRGB, D65/2), bare and
 * under every coat (mirror; glossy -r 0.05, -g20 60, -g60 60, -g85 60)
 * with every base form (sum, through, bare), made energy-conserving by
 * coat_conserve and written by coat_write_rad: the albedo of the text,
 * integrated independently, is at most 1 at the incidences 0..89 (every
 * 5 degrees and 89 for the white, which is the one that needs scaling;
 * 0, 40, 80 with a coarser rule, and 89, for the paints); and it agrees
 * with coat_albedo within 1e-2 (the coarse rule's error; the adaptive one
 * agrees with a fine rule to 1e-5).
 */
static void
test_written_energy(void **state)
{
	static const double fit_white[5] = { 15, 25, 45, 75, 110 };
	const char *gloss_ins[3] = { "d523-20", "d523-60", "d523-85" };
	double alphas[5] = { 0, 0.05, 0, 0, 0 };
	flop_set set;
	lab_space sp;
	err_rec e;
	int pi, cf, form, k, n = 0;
	double worst = 0, diff = 0;

	(void)state;
	err_clear(&e);
	read_paints(&set);
	assert_int_equal(lab_space_init(&sp, "d65/2", "srgb", &e), ERR_OK);
	for (k = 0; k < 3; k++)
		assert_int_equal(coat_alpha_for_gloss(1.5,
			meter_instrument_find(gloss_ins[k]), 60, &alphas[2 + k], &e),
			ERR_OK);
	for (pi = 0; pi <= set.n; pi++) {
		flop_sample white, *s = pi < set.n ? &set.s[pi] : &white;
		flop_curve c;

		if (pi == set.n) {
			memset(&white, 0, sizeof white);
			strcpy(white.name, "white");
			white.illumination = 45;
			white.n = 5;
			for (k = 0; k < 5; k++) {
				white.r[k].aspecular = fit_white[k];
				white.r[k].lab[0] = 100;
			}
		}
		assert_int_equal(flop_fit(s, FLOP_PCHIP, FLOP_CLAMP_HOLD, NULL, 0, &c,
			&e), ERR_OK);
		for (cf = -1; cf < 5; cf++)
			for (form = 0; form < 3; form++) {
		flop_base b;
		coat co;
		coat_energy en;
		coat_split_info si;
		trad_prim m;
		struct rad_eval r;
		char *text = NULL;
		size_t len = 0;
		FILE *mem;
		int ti, every = pi == set.n;

		if (cf < 0 && form > 0)
			continue;       /* no coat: one form */
		assert_int_equal(flop_base_init(&b, &c, &sp, FLOP_NORM_WHITE, &e),
			ERR_OK);
		if (cf >= 0)
			assert_int_equal(coat_init(&co, &b, cf == 0 ? COAT_MIRROR
				: COAT_GLOSSY, 1.5, alphas[cf], (enum coat_ss)form,
				s->illumination, &e), ERR_OK);
		assert_int_equal(coat_conserve(&b, cf >= 0 ? &co : NULL, &en, &e),
			ERR_OK);
		assert_int_equal(coat_split(&b, cf >= 0 ? &co : NULL, &si, &e),
			ERR_OK);
		mem = open_memstream(&text, &len);
		assert_non_null(mem);
		assert_int_equal(coat_write_rad(mem, "paint", &b, cf >= 0 ? &co : NULL,
			&e), ERR_OK);
		assert_int_equal(fclose(mem), 0);
		assert_int_equal(trad_parse(text, &m, 1), 1);
		free(text);
		rad_eval_open(&m, &r);
		for (ti = 0; ti < 90; ti += every ? 5 : 40)
			for (int fine = 0; fine < (ti == 80 ? 3 : 1); fine++) {
			/* and 85, 89 */
			int tj = ti + (fine == 1 ? 5 : fine == 2 ? 9 : 0);

			if (!every && fine == 1)
				continue;
			double alb[3], ss[3], rest;
			int fine_rule = every || tj == 89;

			written_albedo(&r, &m, tj, fine_rule ? 24 : 12,
				fine_rule ? 0.15 : 0.3, alb);
			assert_int_equal(coat_albedo(&b, cf >= 0 ? &co : NULL, tj, ss,
				&rest, &e), ERR_OK);
			for (k = 0; k < 3; k++) {
				if (!(alb[k] <= 1.0))
					fail_msg("%s, coat %d, form %d: albedo %.6f at %d "
						"(coat_albedo: base %.6f coat %.6f)", s->name, cf, form,
						alb[k], tj, ss[k], rest);
				worst = fmax(worst, alb[k]);
				diff = fmax(diff, fabs(alb[k] - ss[k] - rest));
				n++;
			}
			}
		rad_eval_close(&r);
			}
	}
	print_message("written albedo: %d checked, largest %.5f, largest "
		"difference from coat_albedo %.2e\n", n, worst, diff);
	assert_true(diff < 1e-2);
	flop_set_free(&set);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_cal_matches_library),
		cmocka_unit_test(test_written_material_matches_library),
		cmocka_unit_test(test_written_energy),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
