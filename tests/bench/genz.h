/*
 * genz.h -- Genz's six test families on the unit square, with their exact
 * integrals and a fixed stream of random draws: the test set on which
 * the cubature is compared with its peers (bench_cub, test_cubature and
 * doc/cubature.md, which gives the definitions and the peers' method).
 *
 * Families (Genz 1984; difficulty as in his TESTPACK: the c_i drawn
 * uniform in [0, 1] and scaled so that sum c_i = h / 2^e):
 *   oscillatory    cos(2 pi w1 + c.x)                       h 110, e 1.5
 *   product peak   prod 1 / (c_i^-2 + (x_i - w_i)^2)        h 600, e 2
 *   corner peak    (1 + c.x)^-3                             h 600, e 2
 *   gaussian       exp(-sum c_i^2 (x_i - w_i)^2)            h 100, e 1
 *   c0             exp(-sum c_i |x_i - w_i|)                h 150, e 2
 *   discontinuous  exp(c.x) for x1 <= w1 and x2 <= w2, else 0
 *                                                           h 100, e 2
 * with w_i uniform in [0, 1].  Header-only so that the benchmark and the
 * unit test draw the same cases.
 */
#ifndef GONIO_GENZ_H
#define GONIO_GENZ_H

#include <math.h>
#include <stdint.h>

enum genz_family { GENZ_OSCILLATORY, GENZ_PRODUCT_PEAK, GENZ_CORNER_PEAK,
	GENZ_GAUSSIAN, GENZ_C0, GENZ_DISCONTINUOUS, GENZ_N_FAMILY };

static const char *const genz_name[GENZ_N_FAMILY] = { "oscillatory",
	"product peak", "corner peak", "gaussian", "c0", "discontinuous" };

typedef struct genz_case {
	enum genz_family fam;
	double c[2], w[2];
	long calls;
} genz_case;

static inline int
genz_f(const double *x, void *ctx, unsigned fdim, double *fv, double *fe)
{
	genz_case *g = (genz_case *)ctx;
	double dx = x[0] - g->w[0], dy = x[1] - g->w[1];

	(void)fdim;
	(void)fe;
	g->calls++;
	switch (g->fam) {
	case GENZ_OSCILLATORY:
		fv[0] = cos(2 * 3.14159265358979323846 * g->w[0] +
			g->c[0] * x[0] + g->c[1] * x[1]);
		break;
	case GENZ_PRODUCT_PEAK:
		fv[0] = 1 / ((1 / (g->c[0] * g->c[0]) + dx * dx) *
			(1 / (g->c[1] * g->c[1]) + dy * dy));
		break;
	case GENZ_CORNER_PEAK: {
		double s = 1 + g->c[0] * x[0] + g->c[1] * x[1];

		fv[0] = 1 / (s * s * s);
		break;
	}
	case GENZ_GAUSSIAN:
		fv[0] = exp(-(g->c[0] * g->c[0] * dx * dx +
			g->c[1] * g->c[1] * dy * dy));
		break;
	case GENZ_C0:
		fv[0] = exp(-(g->c[0] * fabs(dx) + g->c[1] * fabs(dy)));
		break;
	default:
		fv[0] = x[0] > g->w[0] || x[1] > g->w[1] ? 0.0 :
			exp(g->c[0] * x[0] + g->c[1] * x[1]);
		break;
	}
	return 0;
}

/* Integral of exp(-c |t - w|) over [0, 1]. */
static inline double
genz_c0_1d(double c, double w)
{
	return (2 - exp(-c * w) - exp(-c * (1 - w))) / c;
}

/* The exact integral over [0, 1]^2, each in closed form. */
static inline double
genz_exact(const genz_case *g)
{
	double c0 = g->c[0], c1 = g->c[1], w0 = g->w[0], w1 = g->w[1];

	switch (g->fam) {
	case GENZ_OSCILLATORY: {
		/* d2/dxdy of -cos(t + c.x) is c0 c1 cos(t + c.x) */
		double t = 2 * 3.14159265358979323846 * w0;

		return (-cos(t + c0 + c1) + cos(t + c0) + cos(t + c1) -
			cos(t)) / (c0 * c1);
	}
	case GENZ_PRODUCT_PEAK:
		return c0 * (atan(c0 * (1 - w0)) + atan(c0 * w0)) *
			c1 * (atan(c1 * (1 - w1)) + atan(c1 * w1));
	case GENZ_CORNER_PEAK:
		/* the antiderivative 1 / (2 c0 c1 (1 + c0 x + c1 y)) */
		return (1 / (1 + c0 + c1) - 1 / (1 + c0) - 1 / (1 + c1) + 1) /
			(2 * c0 * c1);
	case GENZ_GAUSSIAN:
		return 3.14159265358979323846 / (4 * c0 * c1) *
			(erf(c0 * (1 - w0)) + erf(c0 * w0)) *
			(erf(c1 * (1 - w1)) + erf(c1 * w1));
	case GENZ_C0:
		return genz_c0_1d(c0, w0) * genz_c0_1d(c1, w1);
	default:
		return expm1(c0 * w0) / c0 * expm1(c1 * w1) / c1;
	}
}

/* splitmix64: a fixed, portable stream of draws in [0, 1). */
static inline double
genz_uniform(uint64_t *s)
{
	uint64_t z = (*s += 0x9E3779B97F4A7C15u);

	z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9u;
	z = (z ^ (z >> 27)) * 0x94D049BB133111EBu;
	z ^= z >> 31;
	return (double)(z >> 11) * 0x1.0p-53;
}

/* The next case of family fam from the stream s. */
static inline void
genz_draw(uint64_t *s, enum genz_family fam, genz_case *g)
{
	static const double h[GENZ_N_FAMILY] = { 110, 600, 600, 100, 150, 100 };
	static const double e[GENZ_N_FAMILY] = { 1.5, 2, 2, 1, 2, 2 };
	double sum;
	int a;

	g->fam = fam;
	g->calls = 0;
	for (a = 0; a < 2; a++) {
		g->w[a] = genz_uniform(s);
		g->c[a] = genz_uniform(s);
	}
	sum = g->c[0] + g->c[1];
	for (a = 0; a < 2; a++)
		g->c[a] *= h[fam] / pow(2.0, e[fam]) / sum;
}

/* The draws of the comparison: GENZ_DRAWS per family, family by family,
 * from GENZ_SEED; tolerances 10^-3 ... 10^-9, relative. */
#define GENZ_SEED 19840101u
#define GENZ_DRAWS 10
#define GENZ_NTOL 7

#endif
