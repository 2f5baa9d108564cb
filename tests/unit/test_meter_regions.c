/*
 * The outer partition of a flux (meter_flux_regions): its regions tile
 * the aperture integrated outside, their values add up to the flux, that
 * flux is the one a gloss reading uses (G = 100 flux / standard), and the
 * sum of the regions' error estimates meets the reading's tolerance.
 *
 * One inner integral (meter_inner_regions): its regions tile the inner
 * aperture, their values add up to the integral, which agrees with the
 * same integral done here over the unmapped aperture, and the regions are
 * small where the lobe is and large away from it.
 */
#include "testutil.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "base/num.h"
#include "cubature/cub.h"
#include "meter/meter.h"

static brdf_inst
ward_gmd(double alpha)
{
	brdf_inst b;
	err_rec e;

	brdf_inst_init(&b, brdf_find("ward-gmd"));
	brdf_inst_set(&b, 0, alpha);
	/* a black base: the diffuse part, integrated apart from the regions,
	 * is zero, so the regions carry the whole flux */
	b.colour[0] = b.colour[1] = b.colour[2] = 0.0;
	assert_int_equal(brdf_inst_finish(&b, &e), ERR_OK);
	return b;
}

typedef struct region_case {
	const char *id;
	double alpha;
	int outer_is_source;    /* D523: source image inside the receptor */
} region_case;

static void
test_regions_tile_and_sum(void **state)
{
	static const region_case cases[] = {
		{ "d523-60", 0.01, 1 },
		{ "d523-20", 0.002, 1 },
		{ "e430-30", 0.005, 0 },  /* the source image overfills the receptor */
	};
	size_t c;

	(void)state;
	for (c = 0; c < sizeof cases / sizeof cases[0]; c++) {
		const meter_instrument *ins = meter_instrument_find(cases[c].id);
		brdf_inst b = ward_gmd(cases[c].alpha);
		meter_opts o;
		meter_work w;
		meter_reading r;
		meter_region *reg;
		size_t n, i;
		double flux, fs, es, area = 0.0, sum = 0.0, hx, hy;
		const double *size;
		long ev;
		int outer_src;
		err_rec e;

		meter_opts_init(&o);
		meter_work_init(&w);
		err_clear(&e);
		assert_int_equal(meter_flux_regions(&ins->geom, 0.0, &b, &o, &w,
			&reg, &n, &outer_src, &flux, &e), ERR_OK);
		assert_int_equal(outer_src, cases[c].outer_is_source);
		size = outer_src ? ins->geom.src : ins->geom.rec;
		hx = tan(0.5 * size[0] * NUM_DEGREE);
		hy = tan(0.5 * size[1] * NUM_DEGREE);
		assert_true(n >= 1);
		for (i = 0; i < n; i++) {
			assert_true(reg[i].lo[0] < reg[i].hi[0]);
			assert_true(reg[i].lo[1] < reg[i].hi[1]);
			assert_true(reg[i].lo[0] >= -hx * (1 + 1e-12) &&
				reg[i].hi[0] <= hx * (1 + 1e-12));
			assert_true(reg[i].lo[1] >= -hy * (1 + 1e-12) &&
				reg[i].hi[1] <= hy * (1 + 1e-12));
			area += (reg[i].hi[0] - reg[i].lo[0]) *
				(reg[i].hi[1] - reg[i].lo[1]);
			sum += reg[i].val;
			assert_true(reg[i].err >= 0.0);
		}
		/* a tiling: the areas add up to the aperture's */
		assert_close(area, 4.0 * hx * hy, 0.0, 1e-12);
		assert_close(sum, flux, 0.0, 1e-12);
		/* the same flux as the gloss reading's */
		assert_int_equal(meter_mirror_flux(&ins->geom, 0.0,
			ins->geom.std_ior, &o, &w, &fs, &es, &ev, &e), ERR_OK);
		assert_int_equal(meter_read(ins, NULL, &b, &o, &w, &r, &e), ERR_OK);
		assert_close(100.0 * flux / fs, r.value, 0.0, 1e-12);
		free(reg);
		meter_work_free(&w);
	}
}

/* The regions' error estimates add up to within the reading's tolerance. */
static void
test_region_errors_within_tolerance(void **state)
{
	const meter_instrument *ins = meter_instrument_find("d523-20");
	brdf_inst b = ward_gmd(0.003);
	meter_opts o;
	meter_work w;
	meter_region *reg;
	size_t n, i;
	double flux, err_sum = 0.0, fs, es;
	long ev;
	int outer_src;
	err_rec e;

	(void)state;
	meter_opts_init(&o);
	o.abs_tol = 0.01;
	meter_work_init(&w);
	assert_int_equal(meter_flux_regions(&ins->geom, 0.0, &b, &o, &w, &reg,
		&n, &outer_src, &flux, &e), ERR_OK);
	assert_int_equal(meter_mirror_flux(&ins->geom, 0.0, ins->geom.std_ior,
		&o, &w, &fs, &es, &ev, &e), ERR_OK);
	for (i = 0; i < n; i++)
		err_sum += reg[i].err;
	assert_true(100.0 * err_sum / fs <= fmax(o.abs_tol,
		o.rel_tol * 100.0 * flux / fs) * (1 + 1e-9));
	free(reg);
	meter_work_free(&w);
}


/* ---- one inner integral ------------------------------------------------ */

/*
 * An aperture of the standards, rebuilt from its definition: centred at
 * polar angle a (degrees, + toward +x) in the plane of incidence, its
 * gnomonic tangent plane spanned by x along e_par and y along the
 * surface's y axis, (e_par, y, centre) right-handed.
 */
typedef struct plane_ap {
	vec3 c, e_par, e_perp;
	double hx, hy;
} plane_ap;

static plane_ap
plane_ap_at(double a_deg, const double size[2])
{
	double a = a_deg * NUM_DEGREE;
	plane_ap p;

	p.c = v3(sin(a), 0.0, cos(a));
	p.e_perp = v3(0.0, 1.0, 0.0);
	p.e_par = v3(cos(a), 0.0, -sin(a));
	p.hx = tan(0.5 * size[0] * NUM_DEGREE);
	p.hy = tan(0.5 * size[1] * NUM_DEGREE);
	return p;
}

/* Direction of tangent-plane point (x, y) and its solid angle per area. */
static vec3
plane_ap_dir(const plane_ap *p, double x, double y, double *jac)
{
	double q = 1.0 + x * x + y * y;
	vec3 d = v3_add(p->c, v3_add(v3_scale(p->e_par, x),
		v3_scale(p->e_perp, y)));

	*jac = 1.0 / (q * sqrt(q));
	return v3_scale(d, 1.0 / sqrt(q));
}

/* The inner integrand over the unmapped tangent plane. */
typedef struct plain_ctx {
	const brdf_inst *b;
	double ks;
	plane_ap in;
	vec3 out_dir;
	int inner_is_receptor;
} plain_ctx;

static int
plain_integrand(const double *x, void *vctx, unsigned fdim, double *fval,
	double *ferr)
{
	const plain_ctx *c = vctx;
	double jac;
	vec3 d = plane_ap_dir(&c->in, x[0], x[1], &jac);

	(void)fdim;
	(void)ferr;
	if (d.z <= 0.0) {
		fval[0] = 0.0;
		return 0;
	}
	/* light from the source into the receptor, whichever is inside */
	fval[0] = c->ks * d.z * jac * (c->inner_is_receptor ?
		c->b->model->lobe(c->b->p, c->out_dir, d) :
		c->b->model->lobe(c->b->p, d, c->out_dir));
	return 0;
}

/* Sorted breakpoints of [-h, h] at m +- w 2^k: a partition that resolves
 * a lobe of width w at m without any map. */
static size_t
seeded_breaks(double h, double m, double w, double *x)
{
	size_t n = 0, i, j;
	int k;

	x[n++] = -h;
	x[n++] = h;
	for (k = -1; k <= 7; k++) {
		double d = w * ldexp(1.0, k);

		if (fabs(m - d) < h)
			x[n++] = m - d;
		if (fabs(m + d) < h)
			x[n++] = m + d;
	}
	for (i = 1; i < n; i++)         /* insertion sort */
		for (j = i; j > 0 && x[j - 1] > x[j]; j--) {
			double t = x[j];

			x[j] = x[j - 1];
			x[j - 1] = t;
		}
	return n;
}

static int
by_value(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;

	return (x > y) - (x < y);
}

static double
median(double *v, size_t n)
{
	qsort(v, n, sizeof *v, by_value);
	return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

typedef struct inner_case {
	const char *id;
	double alpha;
	double at[2];           /* outer point, in outer half-widths */
	int inner_is_receptor;
} inner_case;

static void
test_inner_regions(void **state)
{
	static const inner_case cases[] = {
		{ "d523-60", 0.002, { 0.0, 0.0 }, 1 },
		{ "d523-60", 0.002, { 0.6, -0.8 }, 1 },
		{ "d523-20", 0.0005, { 0.0, 0.0 }, 1 },
		{ "d523-85", 0.001, { -0.5, 0.5 }, 1 },
		/* the source image overfills the receptor: the source inside */
		{ "e430-doi", 0.0005, { 0.3, 0.2 }, 0 },
	};
	size_t c;

	(void)state;
	for (c = 0; c < sizeof cases / sizeof cases[0]; c++) {
		const meter_instrument *ins = meter_instrument_find(cases[c].id);
		const meter_geom *g = &ins->geom;
		brdf_inst b = ward_gmd(cases[c].alpha);
		plane_ap src = plane_ap_at(-g->theta, g->src);
		plane_ap rec = plane_ap_at(g->theta - ins->offset, g->rec);
		plane_ap *out_ap, *in_ap;
		plain_ctx pc;
		meter_opts o;
		meter_work w;
		meter_inner in;
		meter_region *reg;
		cub_opts co;
		cub_result cr;
		cub_rect *cells;
		size_t n, i, nx, ny, n_near = 0, n_far = 0;
		double at[2], wt[3], jac, area = 0.0, sum = 0.0, mx, my;
		double bx[20], by[20], *near, *far;
		long ncell;
		vec3 mir;
		err_rec e;

		b.spec = 1.0;
		meter_opts_init(&o);
		meter_work_init(&w);
		err_clear(&e);
		out_ap = cases[c].inner_is_receptor ? &src : &rec;
		in_ap = cases[c].inner_is_receptor ? &rec : &src;
		at[0] = cases[c].at[0] * out_ap->hx;
		at[1] = cases[c].at[1] * out_ap->hy;
		assert_int_equal(meter_inner_regions(g, ins->offset, &b, &o, at,
			&w, &reg, &n, &in, &e), ERR_OK);
		assert_int_equal(in.inner_is_receptor, cases[c].inner_is_receptor);
		assert_int_equal(in.status, CUB_CONVERGED);
		assert_true(n >= 1);

		/* the mirror image of the outer point, on a flat sample */
		pc.out_dir = plane_ap_dir(out_ap, at[0], at[1], &jac);
		mir = v3(-pc.out_dir.x, -pc.out_dir.y, pc.out_dir.z);
		mx = v3_dot(mir, in_ap->e_par) / v3_dot(mir, in_ap->c);
		my = v3_dot(mir, in_ap->e_perp) / v3_dot(mir, in_ap->c);
		assert_close(in.mirror[0], mx, 1e-14, 1e-12);
		assert_close(in.mirror[1], my, 1e-14, 1e-12);

		/* a tiling of the inner aperture, adding up to the integral */
		for (i = 0; i < n; i++) {
			assert_true(reg[i].lo[0] < reg[i].hi[0]);
			assert_true(reg[i].lo[1] < reg[i].hi[1]);
			assert_true(reg[i].lo[0] >= -in_ap->hx * (1 + 1e-12) &&
				reg[i].hi[0] <= in_ap->hx * (1 + 1e-12));
			assert_true(reg[i].lo[1] >= -in_ap->hy * (1 + 1e-12) &&
				reg[i].hi[1] <= in_ap->hy * (1 + 1e-12));
			assert_true(reg[i].err >= 0.0);
			area += (reg[i].hi[0] - reg[i].lo[0]) *
				(reg[i].hi[1] - reg[i].lo[1]);
			sum += reg[i].val;
		}
		assert_close(area, 4.0 * in_ap->hx * in_ap->hy, 0.0, 1e-12);
		assert_close(sum, in.val, 0.0, 1e-12);

		/* the same integral, unmapped, over a partition seeded at the
		 * mirror point, to a far tighter tolerance */
		brdf_weights(o.weighting, wt);
		pc.b = &b;
		pc.ks = wt[0] + wt[1] + wt[2];  /* s = 1, white highlight */
		pc.in = *in_ap;
		pc.inner_is_receptor = cases[c].inner_is_receptor;
		nx = seeded_breaks(in_ap->hx, mx, in.width[0], bx);
		ny = seeded_breaks(in_ap->hy, my, in.width[1], by);
		cells = malloc(nx * ny * sizeof *cells);
		assert_non_null(cells);
		ncell = cub_grid(bx, nx, by, ny, cells, nx * ny);
		assert_true(ncell > 0);
		co = (cub_opts){ 1, 0.0, 1e-12, 20000000, cells, (size_t)ncell };
		assert_int_equal(cub_integrate(plain_integrand, &pc, NULL, &co,
			&w.outer, &cr, &e), ERR_OK);
		assert_int_equal(cr.status, CUB_CONVERGED);
		/* within the estimate, which the reading's tolerance bounds */
		assert_true(fabs(in.val - cr.val[0]) <= in.err);
		assert_true(in.err <= 1e-5 * in.val);

		/* small regions about the lobe, large ones away from it */
		near = malloc(n * sizeof *near);
		far = malloc(n * sizeof *far);
		assert_non_null(near);
		assert_non_null(far);
		for (i = 0; i < n; i++) {
			double cx = 0.5 * (reg[i].lo[0] + reg[i].hi[0]);
			double cy = 0.5 * (reg[i].lo[1] + reg[i].hi[1]);
			double a = (reg[i].hi[0] - reg[i].lo[0]) *
				(reg[i].hi[1] - reg[i].lo[1]);

			if (fabs(cx - mx) < 10.0 * in.width[0] &&
			    fabs(cy - my) < 10.0 * in.width[1])
				near[n_near++] = a;
			else
				far[n_far++] = a;
		}
		/* measured: 80 to 700 times smaller in area */
		assert_true(n_near >= 4 && n_far >= 4);
		assert_true(median(near, n_near) < 0.05 * median(far, n_far));
		free(near);
		free(far);
		free(cells);
		free(reg);
		meter_work_free(&w);
	}
}

/* No lobe, or an outer point off the aperture: an error, no regions. */
static void
test_inner_regions_refused(void **state)
{
	const meter_instrument *ins = meter_instrument_find("d523-60");
	brdf_inst lambert, b = ward_gmd(0.01);
	double off[2] = { 0.0, tan(1.3 * NUM_DEGREE) };  /* half-width 1.25 */
	meter_opts o;
	meter_work w;
	meter_inner in;
	meter_region *reg;
	size_t n;
	err_rec e;

	(void)state;
	meter_opts_init(&o);
	meter_work_init(&w);
	brdf_inst_init(&lambert, brdf_find("lambert"));
	assert_int_equal(brdf_inst_finish(&lambert, &e), ERR_OK);
	assert_int_equal(meter_inner_regions(&ins->geom, 0.0, &lambert, &o,
		NULL, &w, &reg, &n, &in, &e), ERR_INPUT);
	assert_null(reg);
	assert_int_equal(n, 0);
	assert_int_equal(meter_inner_regions(&ins->geom, 0.0, &b, &o, off, &w,
		&reg, &n, &in, &e), ERR_INPUT);
	assert_null(reg);
	assert_non_null(strstr(e.msg, "outside the source (0.75 x 2.5 deg)"));
	meter_work_free(&w);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_regions_tile_and_sum),
		cmocka_unit_test(test_region_errors_within_tolerance),
		cmocka_unit_test(test_inner_regions),
		cmocka_unit_test(test_inner_regions_refused),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
