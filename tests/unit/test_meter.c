/*
 * Oracle tests of the virtual light meter (standards.md §3): each reading
 * is checked against something computed without the meter's integrator —
 * exact Fresnel ratios, Lambert's polygon formula, the erf small-slope
 * limit, the standard's own reading and its partial capture.
 */
#include "testutil.h"

#include <math.h>
#include <string.h>

#include "base/num.h"
#include "meter/meter.h"

static brdf_inst
material(const char *name, const char *param, double value, double spec)
{
	brdf_inst b;
	err_rec e;

	brdf_inst_init(&b, brdf_find(name));
	if (param != NULL)
		brdf_inst_set(&b, brdf_param_index(b.model, param), value);
	b.spec = spec;
	assert_int_equal(brdf_inst_finish(&b, &e), ERR_OK);
	return b;
}

static meter_reading
read_at(const char *id, const meter_geom *g, const brdf_inst *b,
	const meter_opts *o)
{
	const meter_instrument *ins = meter_instrument_find(id);
	meter_work w;
	meter_reading r;
	err_rec e;

	assert_non_null(ins);
	meter_work_init(&w);
	assert_int_equal(meter_read(ins, g, b, o, &w, &r, &e), ERR_OK);
	meter_work_free(&w);
	assert_int_equal(r.status, CUB_CONVERGED);
	assert_true(r.evals > 0 && r.evals <= meter_budget(o));
	return r;
}

static double
mirror_flux(const meter_geom *g, double offset, double n)
{
	meter_opts o;
	meter_work w;
	double f, err;
	long ev;
	err_rec e;

	meter_opts_init(&o);
	meter_work_init(&w);
	assert_int_equal(meter_mirror_flux(g, offset, n, &o, &w, &f, &err, &ev,
		&e), ERR_OK);
	meter_work_free(&w);
	return f;
}

/*
 * Integral of F(n, cos) cos over the source aperture (F = 1 when n = 0)
 * by a 16 x 16 Gauss-Legendre product: independent of the cubature.
 */
static double
source_integral(const meter_geom *g, double n)
{
	static const double x16[8] = { 0.0950125098376374, 0.2816035507792589,
		0.4580167776572274, 0.6178762444026438, 0.7554044083550030,
		0.8656312023878318, 0.9445750230732326, 0.9894009349916499 };
	static const double w16[8] = { 0.1894506104550685, 0.1826034150449236,
		0.1691565193950025, 0.1495959888165767, 0.1246289712555339,
		0.0951585116824928, 0.0622535239386479, 0.0271524594117541 };
	double t = g->theta * NUM_DEGREE, hx = tan(0.5 * g->src[0] * NUM_DEGREE),
		hy = tan(0.5 * g->src[1] * NUM_DEGREE), sum = 0.0;
	vec3 c = v3(-sin(t), 0, cos(t)), ey = v3(0, 1, 0), ex = v3_cross(ey, c);
	int i, j, si, sj;

	for (i = 0; i < 8; i++)
		for (si = -1; si <= 1; si += 2)
			for (j = 0; j < 8; j++)
				for (sj = -1; sj <= 1; sj += 2) {
					double x = si * x16[i] * hx, y = sj * x16[j] * hy;
					double q = 1 + x * x + y * y;
					vec3 d = v3_add(c, v3_add(v3_scale(ex, x), v3_scale(ey, y)));

					v3_normalize(&d);
					sum += w16[i] * w16[j] * hx * hy * d.z / (q * sqrt(q)) *
						(n > 0 ? num_fresnel_dielectric(n, d.z) : 1.0);
				}
	return sum;
}

/* REQ-D523-SMOOTH: a smooth dielectric of index n reads
 * 100 F(n, theta) / F(1.567, theta) (standards.md §3 table, rounded
 * and at the centre angle: 0.01 GU), and exactly the ratio of the
 * Fresnel-weighted source integrals (the source image lies inside the
 * receptor at every D523 angle). */
static void
test_smooth_dielectric(void **state)
{
	static const char *ids[] = { "d523-20", "d523-60", "d523-85" };
	static const double n[] = { 1.40, 1.50, 1.60, 1.70 };
	static const double table[4][3] = {
		{ 57.05, 71.94, 96.64 }, { 82.05, 89.14, 98.97 },
		{ 109.12, 105.18, 100.39 }, { 137.61, 120.27, 101.22 },
	};
	size_t i, k;

	(void)state;
	for (k = 0; k < 3; k++) {
		const meter_geom *g = &meter_instrument_find(ids[k])->geom;
		double std = mirror_flux(g, 0.0, 1.567);

		for (i = 0; i < 4; i++) {
			double gloss = 100.0 * mirror_flux(g, 0.0, n[i]) / std;

			assert_close(gloss, table[i][k], 0.01, 0);
			assert_close(gloss, 100.0 * source_integral(g, n[i]) /
				source_integral(g, 1.567), 0, 1e-9);
		}
	}
}

/* Cook-Torrance tends to the smooth dielectric as m -> 0; at n = 1.567
 * it is the standard and reads 100. */
static void
test_cook_torrance_limit(void **state)
{
	static const char *ids[] = { "d523-20", "d523-60", "d523-85" };
	static const double expect_15[] = { 82.05, 89.14, 98.97 };
	meter_opts o;
	size_t k;

	(void)state;
	meter_opts_init(&o);
	for (k = 0; k < 3; k++) {
		brdf_inst b = material("cook-torrance", "m", 1e-5, 1.0);
		meter_reading r;

		b.colour[0] = b.colour[1] = b.colour[2] = 0.0;
		brdf_inst_set(&b, 1, 1.567);
		r = read_at(ids[k], NULL, &b, &o);
		assert_close(r.value, 100.0, 0.02, 0);
		brdf_inst_set(&b, 1, 1.5);
		r = read_at(ids[k], NULL, &b, &o);
		assert_close(r.value, expect_15[k], 0.02, 0);
	}
}

/* Lambert's formula: projected solid angle of a spherical polygon with
 * unit vertices d_i, 1/2 sum acos(d_i.d_j) (z . unit(d_i x d_j)). */
static double
projected_solid_angle_n(double theta_deg, const double size[2], vec3 n)
{
	double t = theta_deg * NUM_DEGREE, hx = tan(0.5 * size[0] * NUM_DEGREE),
		hy = tan(0.5 * size[1] * NUM_DEGREE), sum = 0.0;
	vec3 c = v3(sin(t), 0, cos(t)), ey = v3(0, 1, 0), ex = v3_cross(ey, c), d[4];
	static const double sx[4] = { -1, 1, 1, -1 }, sy[4] = { -1, -1, 1, 1 };
	int i;

	for (i = 0; i < 4; i++) {
		d[i] = v3_add(c, v3_add(v3_scale(ex, sx[i] * hx), v3_scale(ey, sy[i] * hy)));
		v3_normalize(&d[i]);
	}
	for (i = 0; i < 4; i++) {
		vec3 a = d[i], b = d[(i + 1) % 4], u = v3_cross(a, b);

		v3_normalize(&u);
		sum += acos(v3_dot(a, b)) * v3_dot(u, n);
	}
	return 0.5 * fabs(sum);
}

static double
projected_solid_angle(double theta_deg, const double size[2])
{
	return projected_solid_angle_n(theta_deg, size, v3(0, 0, 1));
}

/* REQ-LAMBERT: the flux of a diffuser is (rho/pi) Omega_S Omega_R. */
static void
test_lambert_closed_form(void **state)
{
	static const char *ids[] = { "d523-20", "d523-60", "d523-85", "e430-30" };
	static const double approx_gu[] = { 1.20, 2.48, 0.033, -1 };
	meter_opts o;
	meter_work w;
	size_t k;

	(void)state;
	meter_opts_init(&o);
	o.rel_tol = 1e-11;
	meter_work_init(&w);
	for (k = 0; k < sizeof ids / sizeof ids[0]; k++) {
		const meter_geom *g = &meter_instrument_find(ids[k])->geom;
		brdf_inst b = material("lambert", NULL, 0, 0.0);
		double f, err, exact, std;
		long ev;
		int st;
		err_rec e;

		b.colour[0] = b.colour[1] = b.colour[2] = 0.8;
		assert_int_equal(meter_flux(g, 0.0, &b, &o, &w, &f, &err, &ev,
			&st, &e), ERR_OK);
		assert_int_equal(st, CUB_CONVERGED);
		exact = 0.8 / NUM_PI * projected_solid_angle(-g->theta, g->src) *
			projected_solid_angle(g->theta, g->rec);
		assert_close(f, exact, 0, 1e-9);
		assert_true(err <= 1e-9 * exact);
		std = mirror_flux(g, 0.0, g->std_ior);
		if (approx_gu[k] > 0)   /* standards.md's rounded per-unit values */
			assert_close(100.0 * f / std / 0.8, approx_gu[k], 0, 0.02);
	}
	meter_work_free(&w);
}

/* Capture fraction of a uniform source of half-width s through a
 * receptor of half-width r after blurring by a Gaussian of deviation
 * sigma (standards.md §3), by composite Simpson: independent of cubature. */
static double
capture(double s, double r, double sigma)
{
	int n = 4000, i;
	double h = 2.0 * s / n, sum = 0.0;

	for (i = 0; i <= n; i++) {
		double x = -s + i * h, k = 0.5 * (erf((r - x) / (sqrt(2.0) * sigma)) -
			erf((-r - x) / (sqrt(2.0) * sigma)));
		double wgt = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);

		sum += wgt * k;
	}
	return sum * h / 3.0 / (2.0 * s);
}

/* REQ-ERF-LIMIT: as alpha -> 0 the Ward-GMD reading approaches the erf
 * product.  Equal source and receptor make the capture depend on alpha
 * at first order, so the limit is not trivially 100. */
static void
test_erf_small_slope_limit(void **state)
{
	static const double alphas[] = { 4e-3, 2e-3, 1e-3, 5e-4 };
	meter_geom g = meter_instrument_find("d523-60")->geom;
	meter_opts o;
	double prev = INFINITY, smooth;
	size_t i;

	(void)state;
	g.rec[0] = g.src[0];
	g.rec[1] = g.src[1];
	/* a smooth mirror of constant reflectance F(theta) against the
	 * standard, whose F varies over the source */
	smooth = 100.0 * num_fresnel_dielectric(1.567, cos(g.theta * NUM_DEGREE)) *
		source_integral(&g, 0.0) / source_integral(&g, 1.567);
	meter_opts_init(&o);
	o.fresnel_scale = 1;
	o.rel_tol = 1e-7;
	for (i = 0; i < sizeof alphas / sizeof alphas[0]; i++) {
		brdf_inst b = material("ward-gmd", "alpha_x", alphas[i], 1.0);
		double sg = sqrt(2.0) * alphas[i], th = g.theta * NUM_DEGREE;
		double s_par = 0.5 * g.src[0] * NUM_DEGREE, s_perp = 0.5 * g.src[1] * NUM_DEGREE;
		double model, rel;
		meter_reading r;

		b.colour[0] = b.colour[1] = b.colour[2] = 0.0;
		r = read_at("d523-60", &g, &b, &o);
		model = smooth * capture(s_par, s_par, sg) *
			capture(s_perp, s_perp, sg * cos(th));
		rel = fabs(r.value - model) / model;
		print_message("alpha %g: meter %.5f erf %.5f rel %.2e\n",
			alphas[i], r.value, model, rel);
		assert_true(model < 99.0);      /* the case is not trivial */
		assert_true(rel < prev);        /* approached ... */
		prev = rel;
	}
	assert_true(prev < 1e-6);               /* ... and closely */
}

/* REQ-E430-CAPTURE: the E430 source image (0.44 x 5.0) overfills the
 * receptor (0.40 x 3.0); the standard's flux is about 0.545 of what it
 * receives, and that must come out of the integration. */
static void
test_e430_partial_capture(void **state)
{
	const meter_geom *g = &meter_instrument_find("e430-30")->geom;
	double ratio;

	(void)state;
	ratio = mirror_flux(g, 0.0, 1.567) / source_integral(g, 1.567);
	assert_close(ratio, 0.40 / 0.44 * 3.0 / 5.0, 0, 2e-3);
	assert_true(ratio < 0.55 && ratio > 0.54);
}

/* The mirror reads its Fresnel ratio; a perfect mirror (F = 1) reads
 * about 2038 / 999 / 161.5 GU (standards.md §3) - via ior -> large. */
static void
test_doi_and_haze_of_a_mirror(void **state)
{
	brdf_inst b = material("cook-torrance", "m", 1e-5, 1.0);
	meter_opts o;
	meter_reading r;

	(void)state;
	meter_opts_init(&o);
	b.colour[0] = b.colour[1] = b.colour[2] = 0.0;
	brdf_inst_set(&b, 1, 1.567);
	r = read_at("e430-doi", NULL, &b, &o);
	assert_close(r.value, 100.0, 0.01, 0);
	r = read_at("e430-h2", NULL, &b, &o);
	assert_close(r.value, 0.0, 0.001, 0);
	r = read_at("d4039", NULL, &b, &o);
	assert_close(r.value, 0.0, 0.05, 0);
}

/* A Lambertian surface: haze = diffuse flux of the offset receptor, and
 * both sides agree with Lambert's formula at their angles. */
static void
test_haze_of_a_diffuser(void **state)
{
	const meter_instrument *ins = meter_instrument_find("e430-h5");
	brdf_inst b = material("lambert", NULL, 0, 0.0);
	meter_opts o;
	meter_reading r;
	double std, side[2];

	(void)state;
	meter_opts_init(&o);
	o.rel_tol = 1e-9;
	r = read_at("e430-h5", NULL, &b, &o);
	std = mirror_flux(&ins->geom, 0.0, 1.567);
	side[0] = 100.0 * 0.5 / NUM_PI * projected_solid_angle(-30.0, ins->geom.src) *
		projected_solid_angle(30.0 - 5.0, ins->geom.rec) / std;
	side[1] = 100.0 * 0.5 / NUM_PI * projected_solid_angle(-30.0, ins->geom.src) *
		projected_solid_angle(30.0 + 5.0, ins->geom.rec) / std;
	assert_close(r.side[0], side[0], 0, 1e-7);
	assert_close(r.side[1], side[1], 0, 1e-7);
	assert_close(r.value, 0.5 * (side[0] + side[1]), 0, 1e-7);
	/* -hsum: the two sides added */
	o.haze_sum = 1;
	r = read_at("e430-h5", NULL, &b, &o);
	assert_close(r.value, side[0] + side[1], 0, 1e-7);
}


/* REQ-TILT: a diffuser tilted by t in the plane of incidence sees both
 * apertures' projected solid angles about its own normal. */
static void
test_tilted_diffuser(void **state)
{
	static const double tilts[] = { -12.0, 7.5, 20.0 };
	meter_geom g = meter_instrument_find("d523-60")->geom;
	meter_opts o;
	meter_work w;
	size_t k;

	(void)state;
	meter_opts_init(&o);
	o.rel_tol = 1e-11;
	meter_work_init(&w);
	for (k = 0; k < 3; k++) {
		brdf_inst b = material("lambert", NULL, 0, 0.0);
		double t = tilts[k] * NUM_DEGREE, f, err, exact;
		vec3 n = v3(sin(t), 0.0, cos(t));
		long ev;
		int st;
		err_rec e;

		g.tilt = tilts[k];
		assert_int_equal(meter_flux(&g, 0.0, &b, &o, &w, &f, &err, &ev,
			&st, &e), ERR_OK);
		exact = 0.5 / NUM_PI * projected_solid_angle_n(-g.theta, g.src, n) *
			projected_solid_angle_n(g.theta, g.rec, n);
		assert_close(f, exact, 0, 1e-9);
	}
	meter_work_free(&w);
}

/* REQ-ROTATION: turning an anisotropic sample by 90 deg swaps its two
 * roughnesses; an isotropic one does not care. */
static void
test_sample_rotation(void **state)
{
	static const char *ids[] = { "d523-20", "d523-60", "e430-h2", "d4039" };
	meter_opts o;
	size_t k;

	(void)state;
	meter_opts_init(&o);
	o.rel_tol = 1e-7;
	for (k = 0; k < sizeof ids / sizeof ids[0]; k++) {
		meter_geom g = meter_instrument_find(ids[k])->geom;
		brdf_inst a = material("ward", "alpha_x", 0.05, 0.1);
		brdf_inst swapped = material("ward", "alpha_x", 0.2, 0.1);
		brdf_inst iso = material("ward-gmd", "alpha_x", 0.03, 0.1);
		meter_reading r0, r90, ri0, ri37;

		brdf_inst_set(&a, 1, 0.2);
		brdf_inst_set(&swapped, 1, 0.05);
		r0 = read_at(ids[k], &g, &swapped, &o);
		ri0 = read_at(ids[k], &g, &iso, &o);
		g.rotation = 90.0;
		r90 = read_at(ids[k], &g, &a, &o);
		g.rotation = 37.0;
		ri37 = read_at(ids[k], &g, &iso, &o);
		assert_close(r90.value, r0.value, 1e-6, 1e-6);
		assert_close(ri37.value, ri0.value, 1e-6, 1e-6);
		/* and the anisotropy matters: unrotated it reads otherwise */
		g.rotation = 0.0;
		assert_true(fabs(read_at(ids[k], &g, &a, &o).value - r0.value) >
			1e-3 * r0.value);
	}
}

/*
 * The plane of incidence is a plane of symmetry when the lobe is
 * isotropic (or turned by a multiple of 90 degrees): the meter then
 * integrates half of it.  The same reading by the general path -- an
 * anisotropic twin whose widths differ in the last bit, turned by 45
 * degrees, reflects the same light to 1e-15 -- agrees within the two
 * error estimates, and the symmetric path needs far fewer evaluations.
 */
static void
test_plane_symmetry(void **state)
{
	static const char *ids[] = { "d523-20", "d523-60", "d523-85", "e430-30",
		"e430-h2", "d4039" };
	static const double alphas[] = { 0.003, 0.02, 0.15 };
	meter_opts o;
	size_t k, j;

	(void)state;
	meter_opts_init(&o);
	o.rel_tol = 1e-6;
	for (k = 0; k < sizeof ids / sizeof ids[0]; k++)
		for (j = 0; j < sizeof alphas / sizeof alphas[0]; j++) {
			meter_geom g = meter_instrument_find(ids[k])->geom;
			brdf_inst iso = material("ward-gmd", "alpha_x", alphas[j], 0.2);
			brdf_inst twin = iso;
			meter_reading rs, rg;

			brdf_inst_set(&twin, 1, nextafter(alphas[j], 1.0));
			assert_true(brdf_isotropic(&iso) && !brdf_isotropic(&twin));
			rs = read_at(ids[k], &g, &iso, &o);
			g.rotation = 45.0;
			rg = read_at(ids[k], &g, &twin, &o);
			assert_true(fabs(rs.value - rg.value) <= rs.err + rg.err);
			assert_close(rs.value, rg.value, 1e-6, 2e-6);
			assert_true(rs.evals < 0.75 * rg.evals);
		}
}

/* The custom instrument starts from the D523 60 deg geometry and reads
 * what the named instruments read through the same geometry: gloss
 * without an offset, haze (their mean side flux) with one. */
static void
test_custom_instrument(void **state)
{
	const meter_instrument *g60 = meter_instrument_find("d523-60");
	const meter_instrument *h2 = meter_instrument_find("e430-h2");
	meter_instrument c = meter_instrument_custom(0.0);
	brdf_inst b = material("ward-gmd", "alpha_x", 0.02, 0.1);
	meter_opts o;
	meter_work w;
	meter_reading rc, rn;
	err_rec e;

	(void)state;
	meter_opts_init(&o);
	meter_work_init(&w);
	assert_string_equal(c.id, "custom");
	assert_int_equal(c.kind, METER_GLOSS);
	assert_true(memcmp(&c.geom, &g60->geom, sizeof c.geom) == 0);
	assert_int_equal(meter_read(&c, NULL, &b, &o, &w, &rc, &e), ERR_OK);
	assert_int_equal(meter_read(g60, NULL, &b, &o, &w, &rn, &e), ERR_OK);
	assert_true(rc.value == rn.value && rc.evals == rn.evals);
	c = meter_instrument_custom(-2.0);
	assert_int_equal(c.kind, METER_HAZE);
	assert_close(c.offset, 2.0, 0, 0);
	c.geom = h2->geom;
	assert_int_equal(meter_geom_check(&c.geom, c.offset, &e), ERR_OK);
	assert_int_equal(meter_read(&c, NULL, &b, &o, &w, &rc, &e), ERR_OK);
	assert_int_equal(meter_read(h2, NULL, &b, &o, &w, &rn, &e), ERR_OK);
	assert_true(rc.value == rn.value && rc.evals == rn.evals);
	meter_work_free(&w);
}

/*
 * The flux of a lobe (s = 1, black base: rho = f) through a source and a
 * receptor aperture by a 16^4 Gauss-Legendre product over both tangent
 * planes, directions built here: a second method for tilted samples.
 * The receptor is centred at polar angle theta - offset; the sample's
 * normal is tilted by tilt in the plane of incidence.
 */
static double
brute_flux(const meter_geom *g, double offset, double tilt,
	const brdf_inst *b)
{
	static const double x8[8] = { 0.0950125098376374, 0.2816035507792589,
		0.4580167776572274, 0.6178762444026438, 0.7554044083550030,
		0.8656312023878318, 0.9445750230732326, 0.9894009349916499 };
	static const double w8[8] = { 0.1894506104550685, 0.1826034150449236,
		0.1691565193950025, 0.1495959888165767, 0.1246289712555339,
		0.0951585116824928, 0.0622535239386479, 0.0271524594117541 };
	double x16[16], w16[16], t = tilt * NUM_DEGREE, sum = 0.0;
	double ts = -g->theta * NUM_DEGREE, tr = (g->theta - offset) * NUM_DEGREE;
	double hs[2], hr[2];
	vec3 n = v3(sin(t), 0, cos(t)), tx = v3(cos(t), 0, -sin(t)), ty = v3(0, 1, 0);
	vec3 cs = v3(sin(ts), 0, cos(ts)), cr = v3(sin(tr), 0, cos(tr));
	vec3 es = v3_cross(ty, cs), er = v3_cross(ty, cr);
	int i, j, k, l;

	for (i = 0; i < 8; i++) {
		x16[i] = -x8[i];
		x16[8 + i] = x8[i];
		w16[i] = w16[8 + i] = w8[i];
	}
	for (k = 0; k < 2; k++) {
		hs[k] = tan(0.5 * g->src[k] * NUM_DEGREE);
		hr[k] = tan(0.5 * g->rec[k] * NUM_DEGREE);
	}
	for (i = 0; i < 16; i++)
		for (j = 0; j < 16; j++) {
			double sx = x16[i] * hs[0], sy = x16[j] * hs[1];
			double qs = 1 + sx * sx + sy * sy;
			vec3 s = v3_add(cs, v3_add(v3_scale(es, sx), v3_scale(ty, sy)));
			vec3 sl;

			v3_normalize(&s);
			sl = v3(v3_dot(s, tx), v3_dot(s, ty), v3_dot(s, n));
			for (k = 0; k < 16; k++)
				for (l = 0; l < 16; l++) {
					double rx = x16[k] * hr[0], ry = x16[l] * hr[1];
					double qr = 1 + rx * rx + ry * ry;
					vec3 r = v3_add(cr, v3_add(v3_scale(er, rx),
						v3_scale(ty, ry)));
					vec3 rl;

					v3_normalize(&r);
					rl = v3(v3_dot(r, tx), v3_dot(r, ty), v3_dot(r, n));
					sum += w16[i] * w16[j] * w16[k] * w16[l] *
						b->model->lobe(b->p, sl, rl) * sl.z * rl.z /
						(qs * sqrt(qs) * qr * sqrt(qr));
				}
		}
	return sum * hs[0] * hs[1] * hr[0] * hr[1];
}

/*
 * REQ-TILT: on a tilted sample the apertures stay put and the standard
 * stays level (meter.h): gloss and haze are the fluxes through the fixed
 * receptors in percent of the level standard's, DOI compares the
 * sample's own fluxes, all as a brute-force product rule finds them.
 */
static void
test_tilted_readings(void **state)
{
	static const double tilts[] = { -1.5, 0.8 };
	brdf_inst b = material("ward-gmd", "alpha_x", 0.1, 1.0);
	meter_opts o;
	size_t k;

	(void)state;
	b.colour[0] = b.colour[1] = b.colour[2] = 0.0;
	meter_opts_init(&o);
	o.rel_tol = 1e-9;
	o.abs_tol = 0.0;
	for (k = 0; k < 2; k++) {
		const meter_instrument *g60 = meter_instrument_find("d523-60");
		const meter_instrument *h2 = meter_instrument_find("e430-h2");
		const meter_instrument *doi = meter_instrument_find("e430-doi");
		meter_geom g;
		meter_reading r;
		double expect, spec;

		g = g60->geom;
		g.tilt = tilts[k];
		r = read_at("d523-60", &g, &b, &o);
		expect = 100.0 * brute_flux(&g60->geom, 0.0, tilts[k], &b) /
			mirror_flux(&g60->geom, 0.0, 1.567);
		assert_close(r.value, expect, 0, 1e-8);
		g = h2->geom;
		g.tilt = tilts[k];
		r = read_at("e430-h2", &g, &b, &o);
		expect = 50.0 * (brute_flux(&h2->geom, 2.0, tilts[k], &b) +
			brute_flux(&h2->geom, -2.0, tilts[k], &b)) /
			mirror_flux(&h2->geom, 0.0, 1.567);
		assert_close(r.value, expect, 0, 1e-8);
		g = doi->geom;
		g.tilt = tilts[k];
		r = read_at("e430-doi", &g, &b, &o);
		spec = brute_flux(&doi->geom, 0.0, tilts[k], &b);
		expect = 100.0 - 50.0 * (brute_flux(&doi->geom, 0.3, tilts[k], &b) +
			brute_flux(&doi->geom, -0.3, tilts[k], &b)) / spec;
		assert_close(r.value, expect, 1e-7, 1e-8);
		/* and the tilt matters: it is not the level reading */
		assert_true(fabs(r.value - read_at("e430-doi", NULL, &b,
			&o).value) > 1e-4);
	}
}

/* A DOI whose specular receptor misses the image is undefined, never a
 * number: a sharp Phong lobe tilted 9 degrees away. */
static void
test_undefined_doi(void **state)
{
	const meter_instrument *ins = meter_instrument_find("e430-doi");
	brdf_inst b = material("phong", "exponent", 8000, 1.0);
	meter_geom g = ins->geom;
	meter_opts o;
	meter_work w;
	meter_reading r;
	err_rec e;

	(void)state;
	meter_opts_init(&o);
	meter_work_init(&w);
	g.tilt = -9.0;
	assert_int_equal(meter_read(ins, &g, &b, &o, &w, &r, &e), ERR_OK);
	assert_int_equal(r.status, METER_UNDEFINED);
	assert_non_null(strstr(r.note, "DOI is undefined: specular flux"));
	assert_true(isnan(r.value) && isnan(r.side[0]) && isnan(r.side[1]));
	/* untilted, the same lobe has a DOI (its 0.6 deg width spills into
	 * the 0.3 deg side receptors: about 10) */
	assert_int_equal(meter_read(ins, NULL, &b, &o, &w, &r, &e), ERR_OK);
	assert_int_equal(r.status, METER_CONVERGED);
	assert_true(r.value > 5.0 && r.value < 15.0);
	meter_work_free(&w);
}

/*
 * Narrow microfacet lobes: Beckmann slopes of 1e-6 and GGX of 1e-6 to
 * 5e-6 (the low end of their ranges) read the smooth dielectric they tend
 * to -- 100 at the standard's index -- within the default budget, and
 * Cook-Torrance as cheaply as Ward-GMD there.
 */
static void
test_narrow_microfacets(void **state)
{
	static const char *ids[] = { "d523-20", "d523-60", "d523-85", "e430-30" };
	static const struct { const char *model; double width; long most; } c[] = {
		{ "cook-torrance", 1e-6, 40000 }, { "cook-torrance", 2e-6, 40000 },
		{ "ggx", 1e-6, 40000 }, { "ggx", 5e-6, 40000 },
	};
	meter_opts o;
	size_t k, i;

	(void)state;
	meter_opts_init(&o);
	for (i = 0; i < sizeof c / sizeof c[0]; i++)
		for (k = 0; k < sizeof ids / sizeof ids[0]; k++) {
			brdf_inst b = material(c[i].model, NULL, 0, 1.0);
			meter_reading r;

			brdf_inst_set(&b, 0, c[i].width);
			brdf_inst_set(&b, 1, 1.567);
			b.colour[0] = b.colour[1] = b.colour[2] = 0.0;
			r = read_at(ids[k], NULL, &b, &o);
			/* E430's source image overfills its receptor: the
			 * standard and a mirror of its index lose the same */
			assert_close(r.value, 100.0, 0.02, 0);
			assert_true(r.evals <= c[i].most);
		}
}

/*
 * An anisotropic lobe wide along the plane of incidence (alpha_x 0.1)
 * and narrow across it: as alpha_y goes from 1e-3 to 1e-6 the reading
 * tends to its limit (a line lobe), smoothly and cheaply, and the same
 * lobe turned by 90 degrees with its widths swapped reads the same.
 * (Mapped at the larger width in both axes it read the diffuse part
 * alone, 'converged'.)
 */
static void
test_anisotropic_small_width(void **state)
{
	static const double ays[] = { 1e-4, 1e-5, 1e-6 };
	const char *ids[] = { "d523-20", "e430-30" };
	meter_opts o;
	size_t i, k;

	(void)state;
	meter_opts_init(&o);
	for (k = 0; k < 2; k++) {
		meter_geom g = meter_instrument_find(ids[k])->geom;
		brdf_inst b = material("ward", "alpha_x", 0.1, 0.05);
		meter_reading ref, r;

		brdf_inst_set(&b, 1, 1e-3);
		ref = read_at(ids[k], &g, &b, &o);
		for (i = 0; i < sizeof ays / sizeof ays[0]; i++) {
			brdf_inst_set(&b, 0, 0.1);
			brdf_inst_set(&b, 1, ays[i]);
			g.rotation = 0.0;
			r = read_at(ids[k], &g, &b, &o);
			assert_true(fabs(r.value - ref.value) <= r.err + ref.err);
			assert_close(r.value, ref.value, 0, 1e-5);
			assert_true(r.evals < 100000);
			brdf_inst_set(&b, 0, ays[i]);
			brdf_inst_set(&b, 1, 0.1);
			g.rotation = 90.0;
			assert_close(read_at(ids[k], &g, &b, &o).value, r.value, 0,
				1e-12);
		}
	}
}

/*
 * GGX's power-law lobe runs in polar cells about the mirror point; the
 * same model mapped by the tensor maps of the Gaussian lobes (a second
 * method, several times costlier) reads the same within both error
 * estimates, from narrow to wide and with the mirror point inside the
 * receptor or beside it (DOI's side receptors).
 */
static void
test_power_tail_polar(void **state)
{
	static const char *ids[] = { "d523-60", "e430-30", "e430-doi", "d523-85" };
	static const double alphas[] = { 1e-5, 3e-4, 5e-3 };
	brdf_model tensor = *brdf_find("ggx");
	meter_opts o;
	long polar = 0, plain = 0;
	size_t i, k;

	(void)state;
	tensor.power_tail = 0;
	meter_opts_init(&o);
	o.rel_tol = 1e-7;
	for (i = 0; i < sizeof alphas / sizeof alphas[0]; i++)
		for (k = 0; k < sizeof ids / sizeof ids[0]; k++) {
			brdf_inst b = material("ggx", "alpha", alphas[i], 1.0);
			brdf_inst bt = b;
			meter_reading rp, rt;

			bt.model = &tensor;
			rp = read_at(ids[k], NULL, &b, &o);
			rt = read_at(ids[k], NULL, &bt, &o);
			assert_true(fabs(rp.value - rt.value) <= rp.err + rt.err);
			polar += rp.evals;
			plain += rt.evals;
		}
	assert_true(2 * polar < plain);
}

/*
 * The cost is flat in width: across the documented ranges every reading
 * at the default tolerance takes at most 100,000 evaluations for GGX,
 * and Cook-Torrance no more than the isotropic Ward lobe of the same
 * width (the haze index is two readings and left out).
 */
static void
test_flat_cost(void **state)
{
	static const double widths[] = { 1e-6, 1e-5, 1e-4, 1e-3, 3e-3, 1e-2,
		0.1, 1.0 };
	meter_opts o;
	long most[3] = { 0, 0, 0 };
	size_t i;
	int k, m;

	(void)state;
	meter_opts_init(&o);
	for (i = 0; i < sizeof widths / sizeof widths[0]; i++)
		for (k = 0; k < meter_instrument_count(); k++) {
			const meter_instrument *ins = meter_instrument_at(k);
			static const char *models[3] = { "ggx", "cook-torrance",
				"ward-gmd" }, *params[3] = { "alpha", "m", "alpha_x" };

			if (ins->kind == METER_HAZE_INDEX)
				continue;
			for (m = 0; m < 3; m++) {
				brdf_inst b = material(models[m], params[m],
					widths[i], 0.5);
				meter_reading r;

				r = read_at(ins->id, NULL, &b, &o);
				most[m] = r.evals > most[m] ? r.evals : most[m];
			}
		}
	print_message("most evaluations: ggx %ld, cook-torrance %ld, "
		"ward-gmd %ld\n", most[0], most[1], most[2]);
	assert_true(most[0] <= 100000);
	assert_true(most[1] <= 1.1 * most[2]);
}

static void
test_bad_geometry(void **state)
{
	meter_geom g = meter_instrument_find("d523-60")->geom;
	brdf_inst b = material("ward-gmd", "alpha_x", 0.05, 0.05);
	meter_opts o;
	meter_work w;
	meter_reading r;
	err_rec e;

	(void)state;
	meter_opts_init(&o);
	meter_work_init(&w);
	g.theta = 90.0;
	assert_int_equal(meter_read(meter_instrument_find("d523-60"), &g, &b,
		&o, &w, &r, &e), ERR_INPUT);
	assert_non_null(strstr(e.msg, "90"));
	g.theta = 60.0;
	g.src[0] = 95.0;
	assert_int_equal(meter_read(meter_instrument_find("d523-60"), &g, &b,
		&o, &w, &r, &e), ERR_INPUT);
	g.src[0] = 0.75;
	g.theta = 89.7;     /* the source would reach below the horizon */
	assert_int_equal(meter_read(meter_instrument_find("d523-60"), &g, &b,
		&o, &w, &r, &e), ERR_INPUT);
	meter_work_free(&w);
}

/* A budget too small is reported, never exceeded. */
static void
test_budget_reported(void **state)
{
	brdf_inst b = material("ward-gmd", "alpha_x", 1e-3, 0.05);
	meter_opts o;
	meter_work w;
	meter_reading r;
	err_rec e;

	(void)state;
	meter_opts_init(&o);
	o.max_evals = 3000;
	meter_work_init(&w);
	assert_int_equal(meter_read(meter_instrument_find("d523-60"), NULL, &b,
		&o, &w, &r, &e), ERR_OK);
	assert_int_equal(r.status, CUB_BUDGET);
	assert_true(r.evals <= o.max_evals);
	meter_work_free(&w);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_smooth_dielectric),
		cmocka_unit_test(test_cook_torrance_limit),
		cmocka_unit_test(test_lambert_closed_form),
		cmocka_unit_test(test_erf_small_slope_limit),
		cmocka_unit_test(test_e430_partial_capture),
		cmocka_unit_test(test_doi_and_haze_of_a_mirror),
		cmocka_unit_test(test_haze_of_a_diffuser),
		cmocka_unit_test(test_tilted_diffuser),
		cmocka_unit_test(test_sample_rotation),
		cmocka_unit_test(test_plane_symmetry),
		cmocka_unit_test(test_custom_instrument),
		cmocka_unit_test(test_tilted_readings),
		cmocka_unit_test(test_undefined_doi),
		cmocka_unit_test(test_narrow_microfacets),
		cmocka_unit_test(test_anisotropic_small_width),
		cmocka_unit_test(test_power_tail_polar),
		cmocka_unit_test(test_flat_cost),
		cmocka_unit_test(test_bad_geometry),
		cmocka_unit_test(test_budget_reported),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
