#include "lab.h"

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <strings.h>

#include "base/num.h"

/* One consistent set of chromaticities: every white and matrix below is
 * derived from these. */
struct white {
	const char *name;
	double x, y;
};
static const struct white whites[] = {
	{ "d65/2", 0.31270, 0.32900 },
	{ "d65/10", 0.31382, 0.33100 },
	{ "d50/2", 0.34567, 0.35850 },
	{ "d50/10", 0.34773, 0.35952 },
};

static const lab_primaries primaries[] = {
	{ "srgb", { { 0.640, 0.330 }, { 0.300, 0.600 }, { 0.150, 0.060 },
		{ 0.31270, 0.32900 } } },
	{ "radiance", { { 0.640, 0.330 }, { 0.290, 0.600 }, { 0.150, 0.060 },
		{ 1.0 / 3.0, 1.0 / 3.0 } } },
};

/* Bradford cone-response matrix (Lam 1985). */
static const lab_mat3 bradford_cone = { {
	{ 0.8951, 0.2664, -0.1614 },
	{ -0.7502, 1.7135, 0.0367 },
	{ 0.0389, -0.0685, 1.0296 },
} };

void
lab_white_from_xy(double x, double y, double xyz[3])
{
	xyz[0] = x / y;
	xyz[1] = 1.0;
	xyz[2] = (1.0 - x - y) / y;
}

/* An illuminant named alone means its 2 degree observer, as CIE 15 uses
 * the illuminant's name for the 1931 observer. */
static const struct white *
lab_white_find(const char *name)
{
	size_t i;

	if (strcasecmp(name, "d65") == 0)
		name = "d65/2";
	else if (strcasecmp(name, "d50") == 0)
		name = "d50/2";
	for (i = 0; i < sizeof whites / sizeof whites[0]; i++)
		if (strcasecmp(name, whites[i].name) == 0)
			return &whites[i];
	return NULL;
}

int
lab_white_lookup(const char *name, double xyz[3], err_rec *e)
{
	const struct white *w = lab_white_find(name);

	if (w == NULL)
		return err_set(e, ERR_INPUT, "unknown white '%s' (known: %s)",
			name, lab_white_names());
	lab_white_from_xy(w->x, w->y, xyz);
	return ERR_OK;
}

const char *
lab_white_canonical(const char *name)
{
	const struct white *w = lab_white_find(name);

	return w != NULL ? w->name : NULL;
}

const char *
lab_white_names(void)
{
	return "d65/2, d65/10, d50/2, d50/10";
}

int
lab_primaries_lookup(const char *name, const lab_primaries **out, err_rec *e)
{
	size_t i;

	for (i = 0; i < sizeof primaries / sizeof primaries[0]; i++)
		if (strcasecmp(name, primaries[i].name) == 0) {
			*out = &primaries[i];
			return ERR_OK;
		}
	return err_set(e, ERR_INPUT, "unknown primaries '%s' (known: srgb, radiance)",
		name);
}

void
lab_mat3_apply(const lab_mat3 *m, const double v[3], double out[3])
{
	double r[3];
	int i;

	for (i = 0; i < 3; i++)
		r[i] = m->m[i][0] * v[0] + m->m[i][1] * v[1] + m->m[i][2] * v[2];
	memcpy(out, r, sizeof r);
}

void
lab_mat3_mul(const lab_mat3 *a, const lab_mat3 *b, lab_mat3 *out)
{
	lab_mat3 r;
	int i, j;

	for (i = 0; i < 3; i++)
		for (j = 0; j < 3; j++)
			r.m[i][j] = a->m[i][0] * b->m[0][j] + a->m[i][1] * b->m[1][j] +
				a->m[i][2] * b->m[2][j];
	*out = r;
}

int
lab_mat3_invert(const lab_mat3 *mat, lab_mat3 *inv)
{
	const double (*m)[3] = mat->m;
	double c[3][3], det, scale = 0.0;
	int i, j;

	/* cofactors, transposed below */
	c[0][0] = m[1][1] * m[2][2] - m[1][2] * m[2][1];
	c[0][1] = m[1][2] * m[2][0] - m[1][0] * m[2][2];
	c[0][2] = m[1][0] * m[2][1] - m[1][1] * m[2][0];
	c[1][0] = m[0][2] * m[2][1] - m[0][1] * m[2][2];
	c[1][1] = m[0][0] * m[2][2] - m[0][2] * m[2][0];
	c[1][2] = m[0][1] * m[2][0] - m[0][0] * m[2][1];
	c[2][0] = m[0][1] * m[1][2] - m[0][2] * m[1][1];
	c[2][1] = m[0][2] * m[1][0] - m[0][0] * m[1][2];
	c[2][2] = m[0][0] * m[1][1] - m[0][1] * m[1][0];
	det = m[0][0] * c[0][0] + m[0][1] * c[0][1] + m[0][2] * c[0][2];
	for (i = 0; i < 3; i++)
		for (j = 0; j < 3; j++)
			scale = fmax(scale, fabs(m[i][j]));
	/* relative test: a matrix of tiny entries is not singular for it */
	if (!isfinite(det) || fabs(det) <= 1e-12 * scale * scale * scale)
		return ERR_INPUT;
	for (i = 0; i < 3; i++)
		for (j = 0; j < 3; j++)
			inv->m[i][j] = c[j][i] / det;
	return ERR_OK;
}

int
lab_rgb_matrix(const lab_primaries *p, lab_mat3 *rgb_to_xyz, err_rec *e)
{
	lab_mat3 prim, inv;
	double white[3], s[3];
	int i, j;

	for (i = 0; i < 4; i++)
		if (!(p->xy[i][1] > 0.0))
			return err_set(e, ERR_INPUT,
				"primaries '%s': chromaticity y must be positive",
				p->name);
	for (j = 0; j < 3; j++) {
		double col[3];

		lab_white_from_xy(p->xy[j][0], p->xy[j][1], col);
		for (i = 0; i < 3; i++)
			prim.m[i][j] = col[i];
	}
	if (lab_mat3_invert(&prim, &inv) != ERR_OK)
		return err_set(e, ERR_INPUT, "primaries '%s' are collinear", p->name);
	lab_white_from_xy(p->xy[3][0], p->xy[3][1], white);
	/* scale each primary so that R = G = B = 1 is the white */
	lab_mat3_apply(&inv, white, s);
	for (i = 0; i < 3; i++)
		for (j = 0; j < 3; j++)
			rgb_to_xyz->m[i][j] = prim.m[i][j] * s[j];
	return ERR_OK;
}

void
lab_bradford(const double src_white[3], const double dst_white[3], lab_mat3 *m)
{
	lab_mat3 cone_inv, d = { { { 0 } } };
	double src[3], dst[3];
	int i;

	/* the Bradford matrix is regular: its inverse always exists */
	(void)lab_mat3_invert(&bradford_cone, &cone_inv);
	lab_mat3_apply(&bradford_cone, src_white, src);
	lab_mat3_apply(&bradford_cone, dst_white, dst);
	for (i = 0; i < 3; i++)
		d.m[i][i] = dst[i] / src[i];
	lab_mat3_mul(&d, &bradford_cone, m);
	lab_mat3_mul(&cone_inv, m, m);
}

static double
lab_f(double t)
{
	return t > LAB_EPSILON ? cbrt(t) : (LAB_KAPPA * t + 16.0) / 116.0;
}

static double
lab_f_inv(double f)
{
	double f3 = f * f * f;

	return f3 > LAB_EPSILON ? f3 : (116.0 * f - 16.0) / LAB_KAPPA;
}

void
lab_to_xyz(const double lab[3], const double white[3], double xyz[3])
{
	double fy = (lab[0] + 16.0) / 116.0;
	double fx = fy + lab[1] / 500.0;
	double fz = fy - lab[2] / 200.0;
	double y = lab[0] > LAB_KAPPA * LAB_EPSILON ? fy * fy * fy
		: lab[0] / LAB_KAPPA;

	xyz[0] = white[0] * lab_f_inv(fx);
	xyz[1] = white[1] * y;
	xyz[2] = white[2] * lab_f_inv(fz);
}

void
lab_from_xyz(const double xyz[3], const double white[3], double lab[3])
{
	double fx = lab_f(xyz[0] / white[0]);
	double fy = lab_f(xyz[1] / white[1]);
	double fz = lab_f(xyz[2] / white[2]);

	lab[0] = 116.0 * fy - 16.0;
	lab[1] = 500.0 * (fx - fy);
	lab[2] = 200.0 * (fy - fz);
}

int
lab_space_init(lab_space *s, const char *white, const char *prim_name,
	err_rec *e)
{
	const lab_primaries *p = NULL;
	lab_mat3 to_xyz, to_rgb, adapt, adapt_inv;
	int rc, i;

	if ((rc = lab_white_lookup(white, s->white, e)) != ERR_OK)
		return rc;
	if ((rc = lab_primaries_lookup(prim_name, &p, e)) != ERR_OK)
		return rc;
	if ((rc = lab_rgb_matrix(p, &to_xyz, e)) != ERR_OK)
		return rc;
	if (lab_mat3_invert(&to_xyz, &to_rgb) != ERR_OK)
		return err_set(e, ERR_INPUT, "primaries '%s' are singular", p->name);
	lab_white_from_xy(p->xy[3][0], p->xy[3][1], s->rgb_white);
	lab_bradford(s->white, s->rgb_white, &adapt);
	lab_bradford(s->rgb_white, s->white, &adapt_inv);
	lab_mat3_mul(&to_rgb, &adapt, &s->xyz_to_rgb);
	lab_mat3_mul(&adapt_inv, &to_xyz, &s->rgb_to_xyz);
	for (i = 0; i < 3; i++)
		s->luminance[i] = to_xyz.m[1][i];
	snprintf(s->white_name, sizeof s->white_name, "%s", white);
	snprintf(s->primaries_name, sizeof s->primaries_name, "%s", p->name);
	return ERR_OK;
}

void
lab_to_rgb(const lab_space *s, const double lab[3], double rgb[3])
{
	double xyz[3];

	lab_to_xyz(lab, s->white, xyz);
	lab_mat3_apply(&s->xyz_to_rgb, xyz, rgb);
}

void
lab_from_rgb(const lab_space *s, const double rgb[3], double lab[3])
{
	double xyz[3];

	lab_mat3_apply(&s->rgb_to_xyz, rgb, xyz);
	lab_from_xyz(xyz, s->white, lab);
}

double
lab_srgb_encode(double linear)
{
	if (!(linear > 0.0))    /* also maps NaN to black */
		return 0.0;
	if (linear <= 0.0031308)
		return 12.92 * linear;
	return fmin(1.0, 1.055 * pow(linear, 1.0 / 2.4) - 0.055);
}

double
lab_de76(const double lab1[3], const double lab2[3])
{
	return sqrt(num_sq(lab1[0] - lab2[0]) + num_sq(lab1[1] - lab2[1]) +
		num_sq(lab1[2] - lab2[2]));
}

/* Hue angle in degrees, [0, 360); 0 for a neutral. */
static double
hue_deg(double b, double a)
{
	double h;

	if (a == 0.0 && b == 0.0)
		return 0.0;
	h = atan2(b, a) / NUM_DEGREE;
	return h < 0.0 ? h + 360.0 : h;
}

double
lab_de2000(const double lab1[3], const double lab2[3])
{
	const double pow25_7 = 6103515625.0;      /* 25^7 */
	double c1 = hypot(lab1[1], lab1[2]), c2 = hypot(lab2[1], lab2[2]);
	double cbar7 = pow(0.5 * (c1 + c2), 7.0);
	double g = 0.5 * (1.0 - sqrt(cbar7 / (cbar7 + pow25_7)));
	double a1p = (1.0 + g) * lab1[1], a2p = (1.0 + g) * lab2[1];
	double c1p = hypot(a1p, lab1[2]), c2p = hypot(a2p, lab2[2]);
	double h1p = hue_deg(lab1[2], a1p), h2p = hue_deg(lab2[2], a2p);
	double dl = lab2[0] - lab1[0], dc = c2p - c1p, dh, dhh;
	double lbar, cbarp, hbarp, cbarp7, t, dtheta, rc, sl, sc, sh, rt;
	double tl, tc, th;

	if (c1p * c2p == 0.0) {
		dh = 0.0;
		hbarp = h1p + h2p;
	} else {
		dh = h2p - h1p;
		if (dh > 180.0)
			dh -= 360.0;
		else if (dh < -180.0)
			dh += 360.0;
		if (fabs(h1p - h2p) <= 180.0)
			hbarp = 0.5 * (h1p + h2p);
		else if (h1p + h2p < 360.0)
			hbarp = 0.5 * (h1p + h2p + 360.0);
		else
			hbarp = 0.5 * (h1p + h2p - 360.0);
	}
	dhh = 2.0 * sqrt(c1p * c2p) * sin(0.5 * dh * NUM_DEGREE);
	lbar = 0.5 * (lab1[0] + lab2[0]);
	cbarp = 0.5 * (c1p + c2p);
	t = 1.0 - 0.17 * cos((hbarp - 30.0) * NUM_DEGREE)
		+ 0.24 * cos(2.0 * hbarp * NUM_DEGREE)
		+ 0.32 * cos((3.0 * hbarp + 6.0) * NUM_DEGREE)
		- 0.20 * cos((4.0 * hbarp - 63.0) * NUM_DEGREE);
	dtheta = 30.0 * exp(-num_sq((hbarp - 275.0) / 25.0));
	cbarp7 = pow(cbarp, 7.0);
	rc = 2.0 * sqrt(cbarp7 / (cbarp7 + pow25_7));
	sl = 1.0 + 0.015 * num_sq(lbar - 50.0) / sqrt(20.0 + num_sq(lbar - 50.0));
	sc = 1.0 + 0.045 * cbarp;
	sh = 1.0 + 0.015 * cbarp * t;
	rt = -sin(2.0 * dtheta * NUM_DEGREE) * rc;
	tl = dl / sl;
	tc = dc / sc;
	th = dhh / sh;
	return num_safe_sqrt(tl * tl + tc * tc + th * th + rt * tc * th);
}
