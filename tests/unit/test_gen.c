/*
 * The generators' geometry: cells of known shape give the polygons their
 * planarity and corners call for; the vertex normals of a sphere are its
 * radius directions (poles included, by symmetry); a smoothed triangle's
 * functionals are its barycentric coordinates; the step normals of a
 * sphere's profile approach the true normals, a pole's is the axis and a
 * cone's apex keeps its crease.
 */
#include "testutil.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "gen/gen.h"

/* A 1 x 1 grid of four corners, (s0,t0) (s0,t1) (s1,t0) (s1,t1). */
static void
one_cell(gen_grid *g, vec3 *pt, vec3 a, vec3 b, vec3 c, vec3 d)
{
	pt[0] = a;              /* s0 t0 */
	pt[1] = d;              /* s0 t1 */
	pt[2] = b;              /* s1 t0 */
	pt[3] = c;              /* s1 t1 */
	g->pt = pt;
	g->m = g->n = 1;
	g->eps = 1e-12;
}

static void
test_cells(void **state)
{
	gen_grid g;
	gen_poly p[2];
	vec3 pt[4];

	(void)state;
	/* a planar square: one quadrilateral, in corner order */
	one_cell(&g, pt, v3(0, 0, 0), v3(1, 0, 0), v3(1, 1, 0), v3(0, 1, 0));
	assert_int_equal(gen_cell_polys(&g, 0, 0, 0, p), 1);
	assert_int_equal(p[0].nv, 4);
	assert_int_equal(p[0].v[0], 0);
	assert_int_equal(p[0].v[1], 2);
	assert_int_equal(p[0].v[2], 3);
	assert_int_equal(p[0].v[3], 1);
	/* triangles only: two, along a diagonal */
	assert_int_equal(gen_cell_polys(&g, 0, 0, 1, p), 2);
	assert_int_equal(p[0].nv, 3);
	/* not planar: split along the shorter diagonal, here corner 1 to
	 * corner 3 (the far corner pulled out) */
	one_cell(&g, pt, v3(0, 0, 0), v3(1, 0, 0), v3(3, 3, 1), v3(0, 1, 0));
	assert_int_equal(gen_cell_polys(&g, 0, 0, 0, p), 2);
	assert_int_equal(p[0].v[0], 0);
	assert_int_equal(p[0].v[1], 2);
	assert_int_equal(p[0].v[2], 1);
	assert_int_equal(p[1].v[0], 2);
	assert_int_equal(p[1].v[1], 3);
	assert_int_equal(p[1].v[2], 1);
	/* a pole: two corners in one point leave one triangle */
	one_cell(&g, pt, v3(0, 0, 0), v3(1, 0, 0), v3(0, 1, 0), v3(0, 1, 0));
	assert_int_equal(gen_cell_polys(&g, 0, 0, 0, p), 1);
	assert_int_equal(p[0].nv, 3);
	/* all in a line: nothing */
	one_cell(&g, pt, v3(0, 0, 0), v3(1, 0, 0), v3(2, 0, 0), v3(3, 0, 0));
	assert_int_equal(gen_cell_polys(&g, 0, 0, 0, p), 0);
	assert_false(gen_tri_ok(v3(0, 0, 0), v3(1, 0, 0), v3(2, 0, 0)));
	assert_true(gen_tri_ok(v3(0, 0, 0), v3(1, 0, 0), v3(0, 1e-3, 0)));
}

#define R 2.0

static vec3
sphere_point(double s, double t)
{
	return v3(R * cos(2 * NUM_PI * s) * sin(NUM_PI * t),
		R * sin(2 * NUM_PI * s) * sin(NUM_PI * t), -R * cos(NUM_PI * t));
}

static int
sphere(void *ud, double s, double t, vec3 *p, err_rec *e)
{
	(void)ud;
	(void)e;
	*p = sphere_point(s, t);
	return ERR_OK;
}

static void
test_sphere_normals(void **state)
{
	enum { M = 12, N = 6 };
	vec3 pt[(M + 1) * (N + 1)];
	gen_grid g = { pt, M, N, 1e-9 * R };
	gen_normals nm = { NULL, NULL };
	err_rec e;
	long i, j;

	(void)state;
	for (i = 0; i <= M; i++)
		for (j = 0; j <= N; j++)
			pt[gen_grid_at(&g, i, j)] = sphere_point((double)i / M,
				(double)j / N);
	err_clear(&e);
	assert_int_equal(gen_vertex_normals(&g, sphere, NULL, R, &nm, &e),
		ERR_OK);
	for (i = 0; i <= M; i++)
		for (j = 0; j <= N; j++) {
			long k = gen_grid_at(&g, i, j);
			vec3 want = v3_scale(pt[k], 1 / R);

			assert_true(nm.have[k]);
			/* differences of step 1e-5: error ~1e-10; the poles
			 * average symmetric triangles */
			assert_close(nm.n[k].x, want.x, 1e-7, 0);
			assert_close(nm.n[k].y, want.y, 1e-7, 0);
			assert_close(nm.n[k].z, want.z, 1e-7, 0);
		}
	gen_normals_free(&nm);
}

static void
test_smooth_tri(void **state)
{
	vec3 pt[4];
	gen_grid g;
	gen_poly p = { { 0, 2, 1, 0 }, 3 };
	vec3 n[4];
	unsigned char have[4] = { 1, 1, 1, 0 };
	gen_normals nm = { n, have };
	gen_tri t;
	int k, c;

	(void)state;
	one_cell(&g, pt, v3(1, 2, 3), v3(4, 2.5, 3), v3(0, 0, 0),
		v3(1.5, 5, 3.5));
	n[0] = v3(0, 0, 1);
	n[1] = v3(0, 0, -1);    /* the face's other side: replaced */
	n[2] = v3(0, 0.6, 0.8);
	gen_smooth_tri(&g, &nm, &p, &t);
	/* b_k is 1 at corner k, 0 at the others */
	for (k = 0; k < 2; k++)
		for (c = 0; c < 3; c++)
			assert_close(v3_dot(t.w[k], t.v[c]) + t.w0[k],
				c == k + 1 ? 1.0 : 0.0, 1e-12, 0);
	assert_close(t.n[0].z, 1, 0, 0);
	assert_close(t.n[1].y, 0.6, 0, 0);
	{       /* corner 2's normal points away: the face's unit normal */
		vec3 f = v3_cross(v3_sub(t.v[1], t.v[0]), v3_sub(t.v[2], t.v[0]));

		assert_int_equal(v3_normalize(&f), 0);
		assert_close(v3_dot(t.n[2], f), 1, 1e-12, 0);
	}
}

static void
test_rev_normals(void **state)
{
	enum { S = 32 };
	double z[S + 1], r[S + 1];
	gen_seg sn[S + 1];
	long i;

	(void)state;
	/* a sphere's profile from the south pole: at each joint the blended
	 * normal is within the chord's error of the true one */
	for (i = 0; i <= S; i++) {
		z[i] = -cos(NUM_PI * i / S);
		r[i] = sin(NUM_PI * i / S);
	}
	r[0] = r[S] = 0;
	memset(sn, 0, sizeof sn);
	gen_rev_normals(z, r, S, 1e-9, sn);
	for (i = 1; i < S; i++) {
		assert_true(sn[i].ok);
		assert_true(gen_rev_smoothed(&sn[i]));
		assert_close(sn[i].n1[0], sin(NUM_PI * i / S), 2e-3, 0);
		assert_close(sn[i].n1[1], -cos(NUM_PI * i / S), 2e-3, 0);
		assert_close(sn[i].n1[0], sn[i + 1].n0[0], 0, 0);
	}
	/* the poles: the axis */
	assert_close(sn[1].n0[0], 0, 1e-15, 0);
	assert_close(sn[1].n0[1], -1, 1e-15, 0);
	assert_close(sn[S].n1[1], 1, 1e-15, 0);

	/* a cone to an apex on the axis: 90 degrees between the step and its
	 * mirror image, so the crease stays */
	z[0] = 0;
	r[0] = 1;
	z[1] = 1;
	r[1] = 0;
	memset(sn, 0, sizeof sn);
	gen_rev_normals(z, r, 1, 1e-9, sn);
	assert_true(sn[1].ok);
	assert_false(gen_rev_smoothed(&sn[1]));
	assert_close(sn[1].m[0], sqrt(0.5), 1e-15, 0);

	/* a cylinder: every step the same normal, nothing smoothed */
	for (i = 0; i <= 4; i++) {
		z[i] = i;
		r[i] = 1;
	}
	memset(sn, 0, sizeof sn);
	gen_rev_normals(z, r, 4, 1e-9, sn);
	for (i = 1; i <= 4; i++)
		assert_false(gen_rev_smoothed(&sn[i]));
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_cells),
		cmocka_unit_test(test_sphere_normals),
		cmocka_unit_test(test_smooth_tri),
		cmocka_unit_test(test_rev_normals),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
