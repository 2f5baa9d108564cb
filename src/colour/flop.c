/* Interpolants, hold-out errors, flop index and base-coat BRDF (flop.h). */
#include "flop.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

/* Two aspecular angles closer than this are the same angle. */
#define ANGLE_TOL 1e-6

static const char *const kind_names[FLOP_NKINDS] = { "quad", "lngamma",
	"pchip" };

const char *
flop_kind_name(enum flop_kind kind)
{
	return (unsigned)kind < FLOP_NKINDS ? kind_names[kind] : "quad";
}

int
flop_kind_lookup(const char *name, enum flop_kind *kind, err_rec *e)
{
	int k;

	for (k = 0; k < FLOP_NKINDS; k++)
		if (strcasecmp(name, kind_names[k]) == 0) {
			*kind = (enum flop_kind)k;
			return ERR_OK;
		}
	return err_set(e, ERR_INPUT, "unknown interpolant '%s' (known: pchip, "
		"quad, lngamma)", name);
}

int
flop_kind_list(const char *text, enum flop_kind kinds[FLOP_NKINDS], int *n,
	err_rec *e)
{
	char name[32];
	const char *p = text;
	int k, j;

	*n = 0;
	if (strcasecmp(text, "all") == 0) {
		for (k = 0; k < FLOP_NKINDS; k++)
			kinds[(*n)++] = (enum flop_kind)k;
		return ERR_OK;
	}
	for (;;) {
		size_t len = strcspn(p, ",");

		if (len == 0 || len >= sizeof name)
			return err_set(e, ERR_INPUT, "bad interpolant list '%s'", text);
		memcpy(name, p, len);
		name[len] = '\0';
		if (flop_kind_lookup(name, &kinds[*n], e) != ERR_OK)
			return ERR_INPUT;
		for (j = 0; j < *n; j++)
			if (kinds[j] == kinds[*n])
				return err_set(e, ERR_INPUT, "interpolant '%s' named twice",
					name);
		(*n)++;
		if (p[len] == '\0')
			return ERR_OK;
		p += len + 1;
	}
}

double
flop_variable(enum flop_kind kind, double gamma)
{
	return kind == FLOP_QUAD ? gamma : log(gamma);
}

/* The end slope of the three-point formula, kept from overshooting. */
static double
pchip_end(double h0, double h1, double del0, double del1)
{
	double d = ((2.0 * h0 + h1) * del0 - h0 * del1) / (h0 + h1);

	if (d * del0 <= 0.0)
		return 0.0;
	if (del0 * del1 <= 0.0 && fabs(d) > 3.0 * fabs(del0))
		return 3.0 * del0;
	return d;
}

void
flop_pchip_slopes(const double *u, const double *y, int n, double *d)
{
	int i;

	if (n == 2) {
		d[0] = d[1] = (y[1] - y[0]) / (u[1] - u[0]);
		return;
	}
	for (i = 1; i < n - 1; i++) {
		double h0 = u[i] - u[i - 1], h1 = u[i + 1] - u[i];
		double del0 = (y[i] - y[i - 1]) / h0, del1 = (y[i + 1] - y[i]) / h1;
		double w0 = 2.0 * h1 + h0, w1 = h1 + 2.0 * h0;

		/* a turn in the readings is a stationary point of the curve */
		d[i] = del0 * del1 > 0.0 ? (w0 + w1) / (w0 / del0 + w1 / del1)
			: 0.0;
	}
	d[0] = pchip_end(u[1] - u[0], u[2] - u[1], (y[1] - y[0]) / (u[1] - u[0]),
		(y[2] - y[1]) / (u[2] - u[1]));
	d[n - 1] = pchip_end(u[n - 1] - u[n - 2], u[n - 2] - u[n - 3],
		(y[n - 1] - y[n - 2]) / (u[n - 1] - u[n - 2]),
		(y[n - 2] - y[n - 3]) / (u[n - 2] - u[n - 3]));
}

double
flop_pchip_eval(const double *u, const double *y, const double *d, int n,
	double x)
{
	double h, t, t2, t3;
	int i = 0;

	if (!(x > u[0]))
		return y[0];
	if (!(x < u[n - 1]))
		return y[n - 1];
	while (i < n - 2 && x >= u[i + 1])
		i++;
	h = u[i + 1] - u[i];
	t = (x - u[i]) / h;
	t2 = t * t;
	t3 = t2 * t;
	return (2 * t3 - 3 * t2 + 1) * y[i] + (t3 - 2 * t2 + t) * h * d[i] +
		(-2 * t3 + 3 * t2) * y[i + 1] + (t3 - t2) * h * d[i + 1];
}

int
flop_polyfit(const double *u, const double *y, int n, double coef[3])
{
	double mean = 0.0, half = 0.0, a[3][4] = { { 0 } }, d[3];
	int i, j, k, distinct = 0;

	if (n < 3)
		return ERR_INPUT;
	for (i = 0; i < n; i++)
		mean += u[i];
	mean /= n;
	for (i = 0; i < n; i++)
		half = fmax(half, fabs(u[i] - mean));
	if (!(half > 0.0) || !isfinite(half))
		return ERR_INPUT;
	for (i = 0; i < n; i++) {
		for (j = 0; j < i; j++)
			if (fabs(u[i] - u[j]) <= 1e-12 * half)
				break;
		distinct += j == i;
	}
	if (distinct < 3)
		return ERR_INPUT;
	/* normal equations in t = (u - mean)/half, t in [-1, 1], which keeps
	 * them well conditioned whatever the scale of u */
	for (i = 0; i < n; i++) {
		double t = (u[i] - mean) / half, p[5];

		p[0] = 1.0;
		for (k = 1; k < 5; k++)
			p[k] = p[k - 1] * t;
		for (j = 0; j < 3; j++) {
			for (k = 0; k < 3; k++)
				a[j][k] += p[j + k];
			a[j][3] += y[i] * p[j];
		}
	}
	/* Gaussian elimination with partial pivoting */
	for (j = 0; j < 3; j++) {
		int piv = j;

		for (i = j + 1; i < 3; i++)
			if (fabs(a[i][j]) > fabs(a[piv][j]))
				piv = i;
		if (!(fabs(a[piv][j]) > 1e-13 * n))
			return ERR_INPUT;
		if (piv != j)
			for (k = 0; k < 4; k++) {
				double tmp = a[j][k];

				a[j][k] = a[piv][k];
				a[piv][k] = tmp;
			}
		for (i = j + 1; i < 3; i++) {
			double f = a[i][j] / a[j][j];

			for (k = j; k < 4; k++)
				a[i][k] -= f * a[j][k];
		}
	}
	for (j = 2; j >= 0; j--) {
		double s = a[j][3];

		for (k = j + 1; k < 3; k++)
			s -= a[j][k] * d[k];
		d[j] = s / a[j][j];
	}
	/* back to powers of u */
	coef[2] = d[2] / (half * half);
	coef[1] = d[1] / half - 2.0 * d[2] * mean / (half * half);
	coef[0] = d[0] - d[1] * mean / half + d[2] * mean * mean / (half * half);
	return ERR_OK;
}

static int
cmp_double(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;

	return (x > y) - (x < y);
}

static const flop_reading *
reading_at(const flop_sample *s, double gamma)
{
	int i;

	for (i = 0; i < s->n; i++)
		if (fabs(s->r[i].aspecular - gamma) <= ANGLE_TOL)
			return &s->r[i];
	return NULL;
}

static double
poly(const double c[3], double u)
{
	return c[0] + u * (c[1] + u * c[2]);
}

int
flop_fit(const flop_sample *s, enum flop_kind kind, enum flop_clamp clamp,
	const double *angles, int nangles, flop_curve *c, err_rec *e)
{
	double u[FLOP_MAX_ANGLES], y[3][FLOP_MAX_ANGLES];
	int i, j, k, m = 0, need = kind == FLOP_PCHIP ? 2 : 3;

	memset(c, 0, sizeof *c);
	c->kind = kind;
	c->clamp = clamp;
	if (angles != NULL) {
		if (nangles < need || nangles > FLOP_MAX_ANGLES)
			return err_set(e, ERR_INPUT, "%d fit angles: %d to %d are "
				"needed", nangles, need, FLOP_MAX_ANGLES);
		for (i = 0; i < nangles; i++) {
			if (!(angles[i] > 0.0))
				return err_set(e, ERR_INPUT, "fit angle %g: only "
					"positive aspecular angles can be fitted", angles[i]);
			for (j = 0; j < i; j++)
				if (fabs(angles[i] - angles[j]) <= ANGLE_TOL)
					return err_set(e, ERR_INPUT,
						"fit angle %g given twice", angles[i]);
			if (reading_at(s, angles[i]) == NULL)
				return err_set_at(e, ERR_INPUT, s->file, s->line,
					"sample '%s' has no reading at aspecular angle %g",
					s->name, angles[i]);
			c->fit[m++] = reading_at(s, angles[i])->aspecular;
		}
		qsort(c->fit, (size_t)m, sizeof c->fit[0], cmp_double);
	} else {
		for (i = 0; i < s->n; i++)
			if (s->r[i].aspecular > 0.0)
				c->fit[m++] = s->r[i].aspecular;
		if (m < need)
			return err_set_at(e, ERR_INPUT, s->file, s->line,
				"sample '%s' has %d positive aspecular angle%s, at "
				"least %d are needed", s->name, m, m == 1 ? "" : "s",
				need);
	}
	c->nfit = m;
	c->lo = c->fit[0];
	c->hi = c->fit[m - 1];
	for (i = 0; i < m; i++) {
		const flop_reading *r = reading_at(s, c->fit[i]);

		u[i] = flop_variable(kind, c->fit[i]);
		for (k = 0; k < 3; k++)
			y[k][i] = r->lab[k];
	}
	c->hold[0] = c->hold[1] = c->hold[2] = c->hi;
	if (kind == FLOP_PCHIP) {
		for (k = 0; k < 3; k++) {
			memcpy(c->knot_y[k], y[k], (size_t)m * sizeof y[k][0]);
			flop_pchip_slopes(u, y[k], m, c->knot_d[k]);
		}
		return ERR_OK;
	}
	for (k = 0; k < 3; k++) {
		double ss = 0.0, ulo = u[0], uhi = u[m - 1];

		if (flop_polyfit(u, y[k], m, c->coef[k]) != ERR_OK)
			return err_set_at(e, ERR_INPUT, s->file, s->line,
				"sample '%s': cannot fit a quadratic", s->name);
		for (i = 0; i < m; i++)
			ss += num_sq(poly(c->coef[k], u[i]) - y[k][i]);
		c->rms[k] = sqrt(ss / m);
		c->held[k] = 0;
		c->hold[k] = c->hi;
		if (clamp == FLOP_CLAMP_HOLD && c->coef[k][2] != 0.0) {
			double us = -c->coef[k][1] / (2.0 * c->coef[k][2]);

			if (us > ulo && us < uhi) {
				c->held[k] = 1;
				c->hold[k] = kind == FLOP_LNGAMMA ? exp(us) : us;
			}
		}
	}
	return ERR_OK;
}

void
flop_eval(const flop_curve *c, double gamma, double lab[3])
{
	double g = num_clamp(gamma, c->lo, c->hi);
	int k;

	if (c->kind == FLOP_PCHIP) {
		double u[FLOP_MAX_ANGLES];

		for (k = 0; k < c->nfit; k++)
			u[k] = log(c->fit[k]);
		for (k = 0; k < 3; k++)
			lab[k] = flop_pchip_eval(u, c->knot_y[k], c->knot_d[k], c->nfit,
				log(g));
		return;
	}
	for (k = 0; k < 3; k++) {
		double gk = c->held[k] && g > c->hold[k] ? c->hold[k] : g;

		lab[k] = poly(c->coef[k], flop_variable(c->kind, gk));
	}
}

/* Score reading r against curve c as the next hold-out of h. */
static void
holdout_add(flop_holdout *h, const flop_reading *r, const flop_curve *c)
{
	double lab[3];

	flop_eval(c, r->aspecular, lab);
	h->angle[h->n] = r->aspecular;
	h->de00[h->n] = lab_de2000(r->lab, lab);
	h->de76[h->n] = lab_de76(r->lab, lab);
	h->n++;
}

static void
holdout_means(flop_holdout *h)
{
	int i;

	h->mean00 = h->mean76 = h->max00 = 0.0;
	for (i = 0; i < h->n; i++) {
		h->mean00 += h->de00[i];
		h->mean76 += h->de76[i];
		h->max00 = fmax(h->max00, h->de00[i]);
	}
	if (h->n > 0) {
		h->mean00 /= h->n;
		h->mean76 /= h->n;
	}
}

void
flop_holdout_eval(const flop_sample *s, const flop_curve *c, flop_holdout *h)
{
	int i, j;

	memset(h, 0, sizeof *h);
	for (i = 0; i < s->n; i++) {
		const flop_reading *r = &s->r[i];

		if (!(r->aspecular > 0.0))
			continue;
		for (j = 0; j < c->nfit; j++)
			if (fabs(c->fit[j] - r->aspecular) <= ANGLE_TOL)
				break;
		if (j < c->nfit)
			continue;
		holdout_add(h, r, c);
	}
	holdout_means(h);
}

void
flop_holdout_loo(const flop_sample *s, enum flop_kind kind,
	enum flop_clamp clamp, flop_holdout *h)
{
	double pos[FLOP_MAX_ANGLES], rest[FLOP_MAX_ANGLES];
	int i, j, n = 0, m;

	memset(h, 0, sizeof *h);
	for (i = 0; i < s->n; i++)
		if (s->r[i].aspecular > 0.0)
			pos[n++] = s->r[i].aspecular;
	/* readings are sorted: pos ascends; its ends are never left out */
	for (i = 1; i < n - 1; i++) {
		flop_curve c;

		for (j = m = 0; j < n; j++)
			if (j != i)
				rest[m++] = pos[j];
		if (flop_fit(s, kind, clamp, rest, m, &c, NULL) != ERR_OK)
			continue;       /* too few left for this interpolant */
		holdout_add(h, reading_at(s, pos[i]), &c);
	}
	holdout_means(h);
}

int
flop_stats(const double *x, int n, double *mean, double *p95, double *max)
{
	double sum = 0.0, *v;
	int i;

	*mean = *p95 = *max = 0.0;
	if (n <= 0)
		return ERR_OK;
	if ((v = malloc((size_t)n * sizeof *v)) == NULL)
		return ERR_SYSTEM;
	for (i = 0; i < n; i++)
		sum += x[i];
	memcpy(v, x, (size_t)n * sizeof *v);
	qsort(v, (size_t)n, sizeof *v, cmp_double);
	*mean = sum / n;
	*p95 = v[(int)ceil(0.95 * n) - 1];
	*max = v[n - 1];
	free(v);
	return ERR_OK;
}

int
flop_index(double l15, double l45, double l110, double *fi, err_rec *e)
{
	double d = l15 - l110;

	if (!(l45 > 0.0))
		return err_set(e, ERR_INPUT,
			"flop index: L*45 = %g must be positive", l45);
	*fi = copysign(2.69 * pow(fabs(d), 1.11), d) / pow(l45, 0.86);
	return ERR_OK;
}

int
flop_sample_index(const flop_sample *s, const flop_curve *c, double *fi,
	int *measured, err_rec *e)
{
	static const double at[3] = { 15.0, 45.0, 110.0 };
	double l[3];
	int i, rc;

	*measured = 1;
	for (i = 0; i < 3; i++) {
		const flop_reading *r = reading_at(s, at[i]);

		if (r == NULL) {
			*measured = 0;
			break;
		}
		l[i] = r->lab[0];
	}
	if (!*measured) {
		if (c == NULL)
			return err_set_at(e, ERR_INPUT, s->file, s->line,
				"sample '%s' lacks a reading at 15, 45 or 110 degrees",
				s->name);
		for (i = 0; i < 3; i++) {
			double lab[3];

			flop_eval(c, at[i], lab);
			l[i] = lab[0];
		}
	}
	if ((rc = flop_index(l[0], l[1], l[2], fi, e)) != ERR_OK)
		err_prefix(e, "sample '%s'", s->name);
	return rc;
}

/* One angle of the base-coat survey. */
static void
survey(flop_base *b, double gamma, int counts, int *negative)
{
	double lab[3], rgb[3];
	int k, neg = 0;

	flop_eval(&b->curve, gamma, lab);
	lab_to_rgb(&b->space, lab, rgb);
	for (k = 0; k < 3; k++) {
		if (rgb[k] > b->cmax) {
			b->cmax = rgb[k];
			b->cmax_gamma = gamma;
		}
		if (rgb[k] < b->rgb_min) {
			b->rgb_min = rgb[k];
			b->rgb_min_gamma = gamma;
		}
		neg |= rgb[k] < 0.0;
	}
	if (counts)
		*negative += neg;
}

int
flop_base_init(flop_base *b, const flop_curve *c, const lab_space *space,
	enum flop_norm norm, err_rec *e)
{
	int i, negative = 0;

	memset(b, 0, sizeof *b);
	b->curve = *c;
	b->space = *space;
	b->norm = norm;
	b->scale = 1.0;
	b->cmax = -HUGE_VAL;
	b->rgb_min = 0.0;
	b->rgb_min_gamma = c->lo;
	for (i = 0; i <= FLOP_BASE_SAMPLES; i++)
		survey(b, c->lo + (c->hi - c->lo) * i / FLOP_BASE_SAMPLES, 1,
			&negative);
	/* and exactly at the fitted angles and hold points */
	for (i = 0; i < c->nfit; i++)
		survey(b, c->fit[i], 0, NULL);
	for (i = 0; i < 3; i++)
		survey(b, c->hold[i], 0, NULL);
	b->clamped = (double)negative / (FLOP_BASE_SAMPLES + 1);
	if (norm == FLOP_NORM_WHITE)
		b->cmax = 1.0;
	else if (!(b->cmax > 0.0))
		return err_set(e, ERR_INPUT, "the colour is black at every angle, "
			"so it cannot be normalised by its peak");
	return ERR_OK;
}

void
flop_base_at(const flop_base *b, double gamma, double rho[3])
{
	double lab[3], rgb[3];
	int k;

	flop_eval(&b->curve, gamma, lab);
	lab_to_rgb(&b->space, lab, rgb);
	for (k = 0; k < 3; k++)
		rho[k] = fmax(rgb[k], 0.0) * b->scale / (NUM_PI * b->cmax);
}

double
flop_aspect_cos(vec3 n, vec3 l, vec3 v)
{
	/* v . (mirror of l about n) */
	return num_clamp(2.0 * v3_dot(n, l) * v3_dot(n, v) - v3_dot(l, v),
		-1.0, 1.0);
}

void
flop_base_eval(const flop_base *b, vec3 l, vec3 v, double rho[3])
{
	if (!(l.z > 0.0) || !(v.z > 0.0)) {
		rho[0] = rho[1] = rho[2] = 0.0;
		return;
	}
	flop_base_at(b, acos(flop_aspect_cos(v3(0, 0, 1), l, v)) / NUM_DEGREE,
		rho);
}

int
flop_cal_args(const flop_base *b, double args[FLOP_CAL_MAXARGS])
{
	const flop_curve *c = &b->curve;
	int i, j, n = 0;

	args[n++] = (double)c->kind;
	args[n++] = c->lo;
	args[n++] = c->hi;
	for (i = 0; i < 3; i++)
		args[n++] = b->space.white[i];
	for (i = 0; i < 3; i++)
		for (j = 0; j < 3; j++)
			args[n++] = b->space.xyz_to_rgb.m[i][j];
	args[n++] = b->cmax;
	args[n++] = b->scale;
	for (i = 0; i < FLOP_CAL_COAT_SLOTS; i++)
		args[n++] = 0.0;        /* the coat's, filled by coat_cal_args */
	if (c->kind == FLOP_PCHIP) {
		args[n++] = c->nfit;
		for (j = 0; j < c->nfit; j++)
			args[n++] = log(c->fit[j]);
		for (i = 0; i < 3; i++) {
			for (j = 0; j < c->nfit; j++)
				args[n++] = c->knot_y[i][j];
			for (j = 0; j < c->nfit; j++)
				args[n++] = c->knot_d[i][j];
		}
		return n;
	}
	for (i = 0; i < 3; i++)
		for (j = 0; j < 3; j++)
			args[n++] = c->coef[i][j];
	for (i = 0; i < 3; i++)
		args[n++] = c->held[i] ? c->hold[i] : c->hi;
	return n;
}
