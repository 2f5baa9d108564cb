/*
 * psurf -s and cal/smooth.cal together, as a renderer would use them: the
 * tool's output is read back, and for each triangle smooth.cal, loaded by
 * the project's evaluator with the triangle's 17 reals, is evaluated at
 * points of the triangle with N its face normal.  N + perturbation must
 * be the surface's exact normal at the vertices (a sphere, a torus: their
 * normals in closed form), close to it inside the triangle with an error
 * that falls as h^2 (torus at two grid sizes), and the barycentric
 * coordinates must be those a point was built from.  Poles and an apex
 * (where the surface's normal is undefined) get the sum of the face
 * normals around the point, computed here from the polygons; a folded
 * strip gets the face normal where the vertex normal is on the other side.
 *
 * psurf is the one built next to this program (../bin/psurf), or $PSURF.
 * Run from the repository root (or with TOP set to it).
 */
#include "testutil.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "base/err.h"
#include "base/num.h"
#include "cal/cal.h"

static char psurf_bin[1024];

/* ---- psurf's output, read back ------------------------------------------- */

#define MAX_STR 8
#define MAX_REAL 20

typedef struct prim {
	char mod[64], type[32], id[64];
	int nstr, nint, nreal;
	char str[MAX_STR][32];
	double real[MAX_REAL];
} prim;

typedef struct prim_list {
	prim *p;
	int n, cap;
} prim_list;

/* The next token of *s (comment lines skipped), copied into buf. */
static int
next_token(char **s, char *buf, size_t cap)
{
	char *p = *s;
	size_t n = 0;

	for (;;) {
		while (*p == ' ' || *p == '\t' || *p == '\n')
			p++;
		if (*p != '#')
			break;
		while (*p != '\0' && *p != '\n')
			p++;
	}
	if (*p == '\0')
		return 0;
	while (*p != '\0' && *p != ' ' && *p != '\t' && *p != '\n') {
		if (n + 1 < cap)
			buf[n++] = *p;
		p++;
	}
	buf[n] = '\0';
	*s = p;
	return 1;
}

static int
next_count(char **s, int max)
{
	char buf[32], *end;
	long v;

	assert_true(next_token(s, buf, sizeof buf));
	v = strtol(buf, &end, 10);
	assert_true(*end == '\0' && v >= 0 && v <= max);
	return (int)v;
}

static void
parse_prims(char *text, prim_list *out)
{
	char *s = text, tok[64];
	int k;

	memset(out, 0, sizeof *out);
	while (next_token(&s, tok, sizeof tok)) {
		prim *p;

		if (out->n == out->cap) {
			out->cap = out->cap ? 2 * out->cap : 256;
			out->p = realloc(out->p, (size_t)out->cap * sizeof *out->p);
			assert_non_null(out->p);
		}
		p = &out->p[out->n++];
		memset(p, 0, sizeof *p);
		snprintf(p->mod, sizeof p->mod, "%s", tok);
		assert_true(next_token(&s, p->type, sizeof p->type));
		assert_true(next_token(&s, p->id, sizeof p->id));
		p->nstr = next_count(&s, MAX_STR);
		for (k = 0; k < p->nstr; k++)
			assert_true(next_token(&s, p->str[k], sizeof p->str[k]));
		p->nint = next_count(&s, 0);
		p->nreal = next_count(&s, MAX_REAL);
		for (k = 0; k < p->nreal; k++) {
			char buf[64], *end;

			assert_true(next_token(&s, buf, sizeof buf));
			p->real[k] = strtod(buf, &end);
			assert_true(*end == '\0' && isfinite(p->real[k]));
		}
	}
}

/* Run psurf with args (shell words) and read its output. */
static void
run_psurf(const char *args, prim_list *out)
{
	char cmd[2048], *text = NULL;
	size_t len = 0, cap = 0, got;
	FILE *fp;

	assert_true(psurf_bin[0] != '\0');
	snprintf(cmd, sizeof cmd, "'%s' %s", psurf_bin, args);
	fp = popen(cmd, "r");
	assert_non_null(fp);
	do {
		if (cap - len < 65536) {
			cap = cap ? 2 * cap : 1 << 20;
			text = realloc(text, cap);
			assert_non_null(text);
		}
		got = fread(text + len, 1, cap - len - 1, fp);
		len += got;
	} while (got > 0);
	if (pclose(fp) != 0)
		fail_msg("psurf %s: failed", args);
	text[len] = '\0';
	parse_prims(text, out);
	free(text);
}

/* A triangle of -s output: its texfunc's reals and its vertices. */
typedef struct tri {
	double arg[17];
	vec3 p[3];
	vec3 face;              /* unit e1 x e2 */
} tri;

/*
 * The -s output as triangles, checking its form: pairs of a texfunc
 * (sm_dx sm_dy sm_dz smooth.cal, 17 reals) and a triangle it modifies,
 * named mat, name.tK and name.K with K = 1, 2, ...  Returns the count.
 */
static int
smooth_tris(const prim_list *pl, const char *mat, const char *name,
	tri **out)
{
	static const char *const strs[] = { "sm_dx", "sm_dy", "sm_dz",
		"smooth.cal" };
	int n = pl->n / 2, k, i;
	tri *t;

	assert_true(pl->n > 0 && pl->n % 2 == 0);
	t = calloc((size_t)n, sizeof *t);
	assert_non_null(t);
	for (k = 0; k < n; k++) {
		const prim *tf = &pl->p[2 * k], *pg = &pl->p[2 * k + 1];
		char want[64];

		assert_string_equal(tf->mod, mat);
		assert_string_equal(tf->type, "texfunc");
		snprintf(want, sizeof want, "%s.t%d", name, k + 1);
		assert_string_equal(tf->id, want);
		assert_int_equal(tf->nstr, 4);
		for (i = 0; i < 4; i++)
			assert_string_equal(tf->str[i], strs[i]);
		assert_int_equal(tf->nreal, 17);
		assert_string_equal(pg->mod, want);
		assert_string_equal(pg->type, "polygon");
		snprintf(want, sizeof want, "%s.%d", name, k + 1);
		assert_string_equal(pg->id, want);
		assert_int_equal(pg->nstr, 0);
		assert_int_equal(pg->nreal, 9);
		memcpy(t[k].arg, tf->real, sizeof t[k].arg);
		for (i = 0; i < 3; i++)
			t[k].p[i] = v3(pg->real[3 * i], pg->real[3 * i + 1],
				pg->real[3 * i + 2]);
		t[k].face = v3_cross(v3_sub(t[k].p[1], t[k].p[0]),
			v3_sub(t[k].p[2], t[k].p[0]));
		assert_int_equal(v3_normalize(&t[k].face), 0);
	}
	*out = t;
	return n;
}

static vec3
vertex_normal(const tri *t, int k)
{
	return v3(t->arg[8 + 3 * k], t->arg[9 + 3 * k], t->arg[10 + 3 * k]);
}

/* ---- smooth.cal, evaluated as a renderer binds a ray ------------------- */

typedef struct smooth_cal {
	cal_prog *prog;
	cal_state *st;
	int ext[6];             /* Px Py Pz Nx Ny Nz */
	int var[6];             /* sm_dx sm_dy sm_dz sm_b0 sm_b1 sm_b2 */
} smooth_cal;

static void
smooth_open(smooth_cal *sc)
{
	static const char *const ext[] = { "Px", "Py", "Pz", "Nx", "Ny", "Nz" };
	static const char *const var[] = { "sm_dx", "sm_dy", "sm_dz", "sm_b0",
		"sm_b1", "sm_b2" };
	err_rec e;
	int k;

	err_clear(&e);
	sc->prog = cal_prog_new(NULL, &e);
	assert_non_null(sc->prog);
	assert_int_equal(cal_prog_add_ray_vars(sc->prog, &e), ERR_OK);
	if (cal_prog_load_file(sc->prog, test_path("cal/smooth.cal"), &e) !=
	    ERR_OK || cal_prog_link(sc->prog, &e) != ERR_OK)
		fail_msg("%s:%ld: %s", e.file, e.line, e.msg);
	assert_int_equal(cal_prog_check(sc->prog, &e), ERR_OK);
	assert_int_equal(cal_prog_warning_count(sc->prog), 0);
	for (k = 0; k < 6; k++) {
		sc->ext[k] = cal_prog_external(sc->prog, ext[k], &e);
		assert_true(sc->ext[k] >= 0);
		sc->var[k] = cal_prog_variable(sc->prog, var[k], &e);
		assert_true(sc->var[k] >= 0);
	}
	sc->st = cal_state_new(sc->prog, &e);
	assert_non_null(sc->st);
}

static void
smooth_close(smooth_cal *sc)
{
	cal_state_free(sc->st);
	cal_prog_free(sc->prog);
}

/* At point p of triangle t with N its face normal: the shading normal
 * (N + perturbation, renormalised as the renderer does) and b0 b1 b2. */
static vec3
smooth_at(smooth_cal *sc, const tri *t, vec3 p, double b[3])
{
	const double in[6] = { p.x, p.y, p.z, t->face.x, t->face.y, t->face.z };
	double out[6];
	err_rec e;
	vec3 n;
	int k;

	err_clear(&e);
	cal_state_set_args(sc->st, t->arg, 17);
	for (k = 0; k < 6; k++)
		cal_state_set(sc->st, sc->ext[k], in[k]);
	cal_state_new_ray(sc->st);
	for (k = 0; k < 6; k++)
		if (cal_eval_var(sc->st, sc->var[k], &out[k], &e) != ERR_OK)
			fail_msg("smooth.cal: %s", e.msg);
	if (b != NULL)
		for (k = 0; k < 3; k++)
			b[k] = out[3 + k];
	n = v3_add(t->face, v3(out[0], out[1], out[2]));
	assert_int_equal(v3_normalize(&n), 0);
	return n;
}

static double
angle(vec3 a, vec3 b)
{
	return atan2(v3_len(v3_cross(a, b)), v3_dot(a, b));
}

/* ---- surfaces with normals in closed form ---------------------------- */

typedef struct surface {
	const char *args;       /* psurf's arguments after "m name" */
	vec3 (*normal)(vec3 p); /* exact unit normal at (or nearest to) p */
} surface;

/* sphere of radius 1.5 about (.5, -1, 2): normals outward */
#define SPHERE "'1.5*cos(2*PI*s)*sin(PI*t)' '1.5*sin(2*PI*s)*sin(PI*t)' " \
	"'-1.5*cos(PI*t)'"
#define SPHERE_OPTS "-translate .5 -1 2"

static vec3
sphere_normal(vec3 p)
{
	vec3 d = v3_sub(p, v3(.5, -1, 2));

	v3_normalize(&d);
	return d;
}

/* torus about z, radii 1 and .4: the normal points away from the tube's
 * centre circle, at any point off the circle */
#define TORUS "'(1 + .4*cos(2*PI*t))*cos(2*PI*s)' " \
	"'(1 + .4*cos(2*PI*t))*sin(2*PI*s)' '.4*sin(2*PI*t)'"

static vec3
torus_normal(vec3 p)
{
	double r = sqrt(p.x * p.x + p.y * p.y);
	vec3 d = v3_sub(p, v3(p.x / r, p.y / r, 0));

	v3_normalize(&d);
	return d;
}

typedef struct smooth_errors {
	double vertex;          /* worst angle at a vertex */
	double centroid;        /* worst angle of the smooth normal at a centroid */
	double face_ratio;      /* least (face error / smooth error) there */
	double bary;            /* worst barycentric error */
	int ntri;
} smooth_errors;

/* Every triangle of -s output of the surface at m x n cells. */
static void
check_surface(smooth_cal *sc, const char *exprs, int m, int n,
	const char *opts, vec3 (*normal)(vec3), smooth_errors *er,
	unsigned seed)
{
	char args[600];
	prim_list pl;
	tri *t;
	int k, i, c;

	snprintf(args, sizeof args, "m x %s %d %d %s", exprs, m, n, opts);
	run_psurf(args, &pl);
	er->ntri = smooth_tris(&pl, "m", "x", &t);
	er->vertex = er->centroid = er->bary = 0;
	er->face_ratio = HUGE_VAL;
	for (k = 0; k < er->ntri; k++) {
		vec3 cen = v3(0, 0, 0), ns;
		double b[3], scale = 0, ec, ef;

		/* what the functionals' rounding is relative to: their terms */
		for (c = 0; c < 2; c++) {
			const double *a = &t[k].arg[4 * c];
			double far = 0;

			for (i = 0; i < 3; i++)
				far = fmax(far, v3_len(t[k].p[i]));
			scale = fmax(scale, v3_len(v3(a[0], a[1], a[2])) * far +
				fabs(a[3]));
		}
		for (i = 0; i < 3; i++) {
			vec3 nv = smooth_at(sc, &t[k], t[k].p[i], b);

			er->vertex = fmax(er->vertex, angle(nv, normal(t[k].p[i])));
			for (c = 0; c < 3; c++)
				er->bary = fmax(er->bary,
					fabs(b[c] - (c == i)) / scale);
			cen = v3_add(cen, v3_scale(t[k].p[i], 1.0 / 3));
		}
		ns = smooth_at(sc, &t[k], cen, NULL);
		ec = angle(ns, normal(cen));
		ef = angle(t[k].face, normal(cen));
		er->centroid = fmax(er->centroid, ec);
		er->face_ratio = fmin(er->face_ratio, ef / fmax(ec, 1e-300));
		/* a point built from random barycentric coordinates */
		for (i = 0; i < 3; i++) {
			double beta[3], sum = 0;
			vec3 p = v3(0, 0, 0);

			for (c = 0; c < 3; c++)
				sum += beta[c] = (double)rand_r(&seed) / RAND_MAX + .01;
			for (c = 0; c < 3; c++)
				p = v3_add(p, v3_scale(t[k].p[c], beta[c] / sum));
			(void)smooth_at(sc, &t[k], p, b);
			assert_close(b[0] + b[1] + b[2], 1, 1e-15, 0);
			for (c = 0; c < 3; c++)
				er->bary = fmax(er->bary,
					fabs(b[c] - beta[c] / sum) / scale);
		}
	}
	free(t);
	free(pl.p);
}

static void
test_sphere(void **state)
{
	smooth_cal sc;
	smooth_errors er;

	(void)state;
	smooth_open(&sc);
	check_surface(&sc, SPHERE, 48, 24, "-smooth " SPHERE_OPTS, sphere_normal,
	    &er, 1);
	print_message("sphere 48 x 24: %d triangles, vertex %.3g, centroid "
		"%.3g rad, face/smooth >= %.3g, barycentric %.3g\n", er.ntri,
		er.vertex, er.centroid, er.face_ratio, er.bary);
	/* 48 x 22 cells of two triangles, 2 x 48 at the poles of one */
	assert_int_equal(er.ntri, 48 * 22 * 2 + 2 * 48);
	assert_true(er.vertex < 1e-6);
	/* the sphere's normal is linear in the position: interpolated
	 * normals are exact inside too, up to the differences */
	assert_true(er.centroid < 1e-6);
	assert_true(er.face_ratio > 10);
	assert_true(er.bary < 1e-12);
	smooth_close(&sc);
}

static void
test_torus_converges(void **state)
{
	smooth_cal sc;
	smooth_errors coarse, fine;

	(void)state;
	smooth_open(&sc);
	check_surface(&sc, TORUS, 48, 24, "-smooth", torus_normal, &coarse, 2);
	check_surface(&sc, TORUS, 96, 48, "-smooth", torus_normal, &fine, 3);
	print_message("torus 48 x 24: vertex %.3g, centroid %.3g rad, "
		"face/smooth >= %.3g; 96 x 48: vertex %.3g, centroid %.3g, "
		"face/smooth >= %.3g\n", coarse.vertex, coarse.centroid,
		coarse.face_ratio, fine.vertex, fine.centroid, fine.face_ratio);
	assert_true(coarse.vertex < 1e-6 && fine.vertex < 1e-6);
	assert_true(coarse.bary < 1e-12 && fine.bary < 1e-12);
	/* O(h^2): halving h divides the error by about 4 */
	assert_true(coarse.centroid / fine.centroid > 3.5);
	assert_true(coarse.centroid / fine.centroid < 4.5);
	/* the face normal's error is O(h): the worst ratio doubles too */
	assert_true(coarse.face_ratio > 5);
	assert_true(fine.face_ratio > 1.8 * coarse.face_ratio);
	smooth_close(&sc);
}

static int
vec_order(const void *a, const void *b)
{
	const double *x = a, *y = b;
	int k;

	for (k = 0; k < 3; k++)
		if (x[k] != y[k])
			return x[k] < y[k] ? -1 : 1;
	return 0;
}

/* The normal a vertex gets is the same in every triangle at that point
 * (the seam's two columns within the differences' error). */
static void
test_shared_vertex_normals(void **state)
{
	char args[512];
	prim_list pl;
	double (*row)[6];
	tri *t;
	int n, k, i, start, groups = 0;

	(void)state;
	snprintf(args, sizeof args, "m x %s %d %d %s -smooth", SPHERE, 16, 9,
		SPHERE_OPTS);
	run_psurf(args, &pl);
	n = smooth_tris(&pl, "m", "x", &t);
	row = malloc(3 * (size_t)n * sizeof *row);
	assert_non_null(row);
	for (k = 0; k < n; k++)
		for (i = 0; i < 3; i++) {
			vec3 nv = vertex_normal(&t[k], i);
			double *r = row[3 * k + i];

			r[0] = t[k].p[i].x; r[1] = t[k].p[i].y; r[2] = t[k].p[i].z;
			r[3] = nv.x; r[4] = nv.y; r[5] = nv.z;
		}
	qsort(row, 3 * (size_t)n, sizeof *row, vec_order);
	for (start = 0; start < 3 * n; groups++) {
		int end = start + 1;

		while (end < 3 * n && vec_order(row[start], row[end]) == 0) {
			for (i = 3; i < 6; i++)
				assert_close(row[end][i], row[start][i], 1e-10, 0);
			end++;
		}
		start = end;
	}
	/* the points: 15 x 8 between the poles, and the poles */
	assert_int_equal(groups, 16 * 8 + 2);
	free(row);
	free(t);
	free(pl.p);
}

/*
 * An apex where dP/ds vanishes: an oblique elliptic cone, x = t (2 cos + 1),
 * y = t sin, z = t.  Every triangle at the apex gets there the normalised sum of the
 * unit normals of all the triangles at the apex.
 */
static void
test_apex_gets_face_sum(void **state)
{
	prim_list pl;
	vec3 sum = v3(0, 0, 0);
	tri *t;
	int n, k, i, at_apex = 0;

	(void)state;
	run_psurf("m c 't*(2*cos(2*PI*s) + 1)' 't*sin(2*PI*s)' 't + .25' 20 5 -smooth",
		&pl);
	n = smooth_tris(&pl, "m", "c", &t);
	for (k = 0; k < n; k++)
		for (i = 0; i < 3; i++)
			if (v3_len(v3_sub(t[k].p[i], v3(0, 0, .25))) < 1e-12)
				sum = v3_add(sum, t[k].face);
	assert_int_equal(v3_normalize(&sum), 0);
	for (k = 0; k < n; k++)
		for (i = 0; i < 3; i++)
			if (v3_len(v3_sub(t[k].p[i], v3(0, 0, .25))) < 1e-12) {
				vec3 nv = vertex_normal(&t[k], i);

				assert_true(angle(nv, sum) < 1e-10);
				at_apex++;
			}
	assert_int_equal(at_apex, 20);
	free(t);
	free(pl.p);
}

/*
 * A strip of a cylinder curled by theta(s) = .6 s + 4 s^3 over two cells:
 * the first spans .8 rad, the second 3.8 rad, more than half a turn, so
 * its chords face away from the normals at their ends.  The surface's
 * normal dP/ds x dP/dt = theta' (-cos, 0, -sin) is kept where it lies on
 * the triangle's side and replaced by the face normal where it does not.
 */
static void
test_fold_gets_face_normal(void **state)
{
	smooth_cal sc;
	prim_list pl;
	tri *t;
	int n, k, i, folds = 0, kept = 0;

	(void)state;
	smooth_open(&sc);
	run_psurf("m f 'cos(.6*s + 4*s*s*s)' 't' 'sin(.6*s + 4*s*s*s)' 2 1 -smooth",
		&pl);
	n = smooth_tris(&pl, "m", "f", &t);
	assert_int_equal(n, 4);
	for (k = 0; k < n; k++)
		for (i = 0; i < 3; i++) {
			vec3 p = t[k].p[i], exact = v3(-p.x, 0, -p.z), want, got;

			assert_int_equal(v3_normalize(&exact), 0);
			if (v3_dot(exact, t[k].face) > 0) {
				want = exact;
				kept++;
			} else {
				want = t[k].face;
				folds++;
			}
			assert_true(angle(vertex_normal(&t[k], i), want) < 1e-6);
			got = smooth_at(&sc, &t[k], p, NULL);
			assert_true(angle(got, want) < 1e-6);
		}
	/* every corner of the first cell's two triangles is kept (half its
	 * span, .4 rad, from the chord's normal), every corner of the
	 * second's folds (1.9 rad); the point at s = 1/2 has both */
	assert_int_equal(kept, 6);
	assert_int_equal(folds, 6);
	free(t);
	free(pl.p);
	smooth_close(&sc);
}

/* Without -s: polygons of the material only, no texfunc. */
static void
test_plain_output_has_no_texfunc(void **state)
{
	char args[512];
	prim_list pl;
	int k, quads = 0;

	(void)state;
	snprintf(args, sizeof args, "m x %s %d %d %s", SPHERE, 8, 4,
		SPHERE_OPTS);
	run_psurf(args, &pl);
	assert_int_equal(pl.n, 32);
	for (k = 0; k < pl.n; k++) {
		assert_string_equal(pl.p[k].mod, "m");
		assert_string_equal(pl.p[k].type, "polygon");
		quads += pl.p[k].nreal == 12;
	}
	assert_int_equal(quads, 16);
	free(pl.p);
}

int
main(int argc, char **argv)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_sphere),
		cmocka_unit_test(test_torus_converges),
		cmocka_unit_test(test_shared_vertex_normals),
		cmocka_unit_test(test_apex_gets_face_sum),
		cmocka_unit_test(test_fold_gets_face_normal),
		cmocka_unit_test(test_plain_output_has_no_texfunc),
	};
	const char *env = getenv("PSURF");

	(void)argc;
	if (env != NULL && env[0] != '\0') {
		snprintf(psurf_bin, sizeof psurf_bin, "%s", env);
	} else {
		const char *slash = strrchr(argv[0], '/');
		int dir = slash != NULL ? (int)(slash - argv[0]) : 1;

		snprintf(psurf_bin, sizeof psurf_bin, "%.*s/../bin/psurf", dir,
			slash != NULL ? argv[0] : ".");
	}
	if (access(psurf_bin, X_OK) != 0) {
		fprintf(stderr, "test_smooth: no psurf at %s (build it, or set "
			"PSURF)\n", psurf_bin);
		return 1;
	}
	return cmocka_run_group_tests(tests, NULL, NULL);
}
