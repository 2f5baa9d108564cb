/*
 * revolve -s and cal/revsmooth.cal together, as a renderer uses them: the
 * tool's output is read back with the scene reader, and for each smoothed
 * cone or cup revsmooth.cal, loaded by the project's evaluator with the
 * texture's reals, is evaluated at points of the primitive with N its own
 * normal there.  For a sphere (its normal in closed form) N + perturbation
 * must be the sphere's normal everywhere: at the profile's points (where
 * two equal chords meet the mean of their normals is the radius; at the
 * poles the axis), and between them, where the normalised blend of the
 * ends' normals turns exactly as the chord's points do; a can (a cylinder
 * with a flat base and lid) keeps its creases: nothing of it is smoothed,
 * nor is a cone next to a ring (rings stay flat).
 *
 * revolve is the one built next to this program (../bin/revolve), or
 * $REVOLVE.  Run from the repository root (or with TOP set to it).
 */
#include "testutil.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/err.h"
#include "base/num.h"
#include "cal/cal.h"
#include "scene/scene.h"

static char revolve_bin[1024];

/* Run revolve with args (material m) and read its output into s, after
 * m itself (s->mat[0]). */
static void
run_revolve(const char *args, scene *s)
{
	static const char mat[] = "void plastic m 0 0 5 1 1 1 0 0\n";
	char cmd[2048], *text = NULL;
	size_t len = 0, cap = 0, n;
	FILE *fp;
	err_rec e;

	snprintf(cmd, sizeof cmd, "'%s' %s", revolve_bin, args);
	fp = popen(cmd, "r");
	assert_non_null(fp);
	for (;;) {
		if (len + 4096 > cap) {
			cap = 2 * cap + 4096;
			text = realloc(text, cap);
			assert_non_null(text);
		}
		n = fread(text + len, 1, cap - len, fp);
		if (n == 0)
			break;
		len += n;
	}
	assert_int_equal(pclose(fp), 0);
	scene_init(s);
	if (scene_read_text(s, mat, strlen(mat), "mat", NULL, &e) != ERR_OK ||
	    scene_read_text(s, text, len, "revolve", NULL, &e) != ERR_OK)
		fail_msg("%s:%ld: %s", e.file, e.line, e.msg);
	free(text);
}

typedef struct smoother {
	cal_prog *p;
	cal_state *st;
	int ext[9], d[3];       /* Px Py Pz Nx Ny Nz, rs_dx rs_dy rs_dz */
} smoother;

static void
smoother_open(smoother *sm)
{
	static const char *const ext[6] = { "Px", "Py", "Pz", "Nx", "Ny", "Nz" };
	static const char *const d[3] = { "rs_dx", "rs_dy", "rs_dz" };
	err_rec e;
	int k;

	sm->p = cal_prog_new(NULL, &e);
	assert_non_null(sm->p);
	assert_int_equal(cal_prog_add_ray_vars(sm->p, &e), ERR_OK);
	if (cal_prog_load_file(sm->p, test_path("cal/revsmooth.cal"), &e) !=
	    ERR_OK || cal_prog_link(sm->p, &e) != ERR_OK)
		fail_msg("revsmooth.cal: %s:%ld: %s", e.file, e.line, e.msg);
	for (k = 0; k < 6; k++)
		assert_true((sm->ext[k] = cal_prog_external(sm->p, ext[k], &e)) >= 0);
	for (k = 0; k < 3; k++)
		assert_true((sm->d[k] = cal_prog_variable(sm->p, d[k], &e)) >= 0);
	sm->st = cal_state_new(sm->p, &e);
	assert_non_null(sm->st);
}

static void
smoother_close(smoother *sm)
{
	cal_state_free(sm->st);
	cal_prog_free(sm->p);
}

/* N + perturbation at point p of a surface of normal n, for the texture's
 * reals. */
static vec3
smoothed_normal(smoother *sm, const scene_prim *tex, vec3 p, vec3 n)
{
	double v[6] = { p.x, p.y, p.z, n.x, n.y, n.z }, d[3];
	err_rec e;
	int k;

	cal_state_new_ray(sm->st);
	for (k = 0; k < 6; k++)
		cal_state_set(sm->st, sm->ext[k], v[k]);
	cal_state_set_args(sm->st, tex->real, tex->nreal);
	for (k = 0; k < 3; k++)
		if (cal_eval_var(sm->st, sm->d[k], &d[k], &e) != ERR_OK)
			fail_msg("revsmooth.cal: %s", e.msg);
	return v3(n.x + d[0], n.y + d[1], n.z + d[2]);
}

/* Point and normal of cone or cup c at fraction u of its length, azimuth
 * phi: the normal is (dz, -dr) normalised in the profile's plane, which
 * points away from the axis for a cone (z rising) and toward it for a cup
 * (the rules revolve writes by). */
static void
cone_point(const scene_prim *c, double u, double phi, vec3 *p, vec3 *n)
{
	const double *a = c->real;
	double z0 = a[2], z1 = a[5], r0 = a[6], r1 = a[7];
	double r = r0 + u * (r1 - r0), dz = z1 - z0, dr = r1 - r0;
	double len = sqrt(dz * dz + dr * dr), nr = dz / len, nz = -dr / len;

	*p = v3(a[0] + r * cos(phi), a[1] + r * sin(phi), z0 + u * dz);
	*n = v3(nr * cos(phi), nr * sin(phi), nz);
}

static void
test_sphere(void **state)
{
	scene s;
	smoother sm;
	int i, checked = 0;
	double worst_vertex = 0, worst_ratio = 0;

	(void)state;
	/* the unit sphere about (0, 0, 0), bottom to top, normals out */
	run_revolve("m ball '-cos(PI*t)' 'sin(PI*t)' 24 -smooth", &s);
	smoother_open(&sm);
	for (i = 0; i < s.nsurf; i++) {
		const scene_prim *c = &s.surf[i];
		const scene_prim *tex;
		double u;

		assert_true(c->kind == SCENE_CONE);
		assert_true(c->modifier >= 0);
		tex = &s.mat[c->modifier];
		/* every step of a smooth profile is smoothed */
		assert_int_equal(tex->kind, SCENE_TEXFUNC);
		assert_string_equal(tex->str[3], "revsmooth.cal");
		assert_int_equal(tex->nreal, 8);
		for (u = 0; u <= 1.0001; u += 0.25) {
			double phi = 0.7 + 2.1 * u;
			vec3 p, n, sn, exact;

			cone_point(c, u, phi, &p, &n);
			sn = smoothed_normal(&sm, tex, p, n);
			assert_close(v3_len(sn), 1, 0, 1e-12);
			exact = p;
			v3_normalize(&exact);
			if (u == 0 || u == 1) {
				worst_vertex = fmax(worst_vertex,
					v3_len(v3_sub(sn, exact)));
			} else if (u != 0.5) {
				/* between the points the cone's own normal is off
				 * by about h/4, the smoothed one not at all */
				worst_ratio = fmax(worst_ratio,
					v3_len(v3_sub(sn, exact)) /
					v3_len(v3_sub(n, exact)));
			}
			checked++;
		}
	}
	assert_true(checked > 80);
	assert_true(worst_vertex < 1e-9);
	assert_true(worst_ratio < 0.2);
	smoother_close(&sm);
	scene_free(&s);
}

/* A can's base, wall and lid meet at right angles: nothing is smoothed,
 * and without -s nothing changes but the command line. */
static void
test_creases_kept(void **state)
{
	scene s, plain;
	int i;

	(void)state;
	run_revolve("m can 'if(t - .5, 1, 0)' 'if(t - .1, if(.9 - t, 1, 0), 0)' "
		"3 -smooth", &s);
	run_revolve("m can 'if(t - .5, 1, 0)' 'if(t - .1, if(.9 - t, 1, 0), 0)' "
		"3", &plain);
	assert_int_equal(s.nmat, 1);    /* m alone: no texture */
	assert_int_equal(s.nsurf, plain.nsurf);
	for (i = 0; i < s.nsurf; i++) {
		assert_int_equal(s.surf[i].kind, plain.surf[i].kind);
		assert_int_equal(s.surf[i].nreal, plain.surf[i].nreal);
		assert_memory_equal(s.surf[i].real, plain.surf[i].real,
			(size_t)s.surf[i].nreal * sizeof *s.surf[i].real);
	}
	scene_free(&s);
	scene_free(&plain);
	/* a cone meeting a ring 16 degrees off: rings stay flat, so they
	 * are creases too and the cone keeps its own normal */
	run_revolve("m v 'if(t - .5, .3, .6*t)' '2 - 2*t' 2 -smooth", &s);
	assert_int_equal(s.nmat, 1);
	assert_int_equal(s.nsurf, 2);
	assert_int_equal(s.surf[1].kind, SCENE_RING);
	scene_free(&s);
}

int
main(int argc, char **argv)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_sphere),
		cmocka_unit_test(test_creases_kept),
	};
	const char *env = getenv("REVOLVE");

	(void)argc;
	if (env != NULL) {
		snprintf(revolve_bin, sizeof revolve_bin, "%s", env);
	} else {
		const char *slash = strrchr(argv[0], '/');

		snprintf(revolve_bin, sizeof revolve_bin, "%.*s/../bin/revolve",
			slash != NULL ? (int)(slash - argv[0]) : 1,
			slash != NULL ? argv[0] : ".");
	}
	return cmocka_run_group_tests(tests, NULL, NULL);
}
