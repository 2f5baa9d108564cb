/*
 * render_pattern.c -- Radiance's patterns: colorfunc and brightfunc
 * multiply the colour of what they modify by their expressions of the ray
 * variables (p_func.c); brightdata, colordata and colorpict by values
 * interpolated in data files and pictures at coordinates the expressions
 * give (p_data.c), read as data.c describes them.
 */
#include "render_func.h"

#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/parse.h"
#include "image/img.h"

/* Largest data file read (bytes) and number of values. */
#define RT_DATA_MAX_BYTES ((size_t)1 << 28)
#define RT_DATA_MAX_VALUES (1L << 26)

int
rt_pattern_apply(rt_thread *t, const rt_mat *m, const rt_func_ray *r,
	double pcol[3])
{
	double v[3] = { 1, 1, 1 };
	int i;

	if (m->kind == RT_BRIGHTDATA || m->kind == RT_COLORDATA ||
	    m->kind == RT_COLORPICT) {
		if (rt_func_data_colour(t, m, r, v) != 0)
			return -1;
	} else if (rt_func_values(t, m, r, v) != 0) {
		return -1;              /* a compute error leaves the colour */
	}
	if (m->kind == RT_BRIGHTFUNC || m->kind == RT_BRIGHTDATA)
		v[1] = v[2] = v[0];
	for (i = 0; i < 3; i++)
		pcol[i] *= v[i];
	return 0;
}

void
rt_data_free(rt_data *d)
{
	int i;

	if (d == NULL)
		return;
	for (i = 0; i < d->nd; i++)
		free(d->dim[i].p);
	free(d->val);
	free(d);
}

/* The words of a data file, "#" comments to the end of a line skipped. */
typedef struct data_words {
	const char *p, *end, *name;
	err_rec *e;
} data_words;

static int
next_number(data_words *w, const char *what, double *out)
{
	char buf[64];
	const char *problem;
	size_t n = 0;

	for (;;) {
		while (w->p < w->end && isspace((unsigned char)*w->p))
			w->p++;
		if (w->p < w->end && *w->p == '#') {
			while (w->p < w->end && *w->p != '\n')
				w->p++;
			continue;
		}
		break;
	}
	if (w->p >= w->end)
		return err_set(w->e, ERR_INPUT, "data file '%s' ends before its %s",
			w->name, what);
	while (w->p < w->end && !isspace((unsigned char)*w->p) && *w->p != '#') {
		if (n + 1 < sizeof buf)
			buf[n++] = *w->p;
		w->p++;
	}
	buf[n] = '\0';
	if ((problem = parse_real_problem(buf, out)) != NULL)
		return err_set(w->e, ERR_INPUT, "data file '%s': %s '%s' %s",
			w->name, what, buf, problem);
	return ERR_OK;
}

static int
read_whole(const char *path, char **text, size_t *len, err_rec *e)
{
	FILE *fp = fopen(path, "rb");
	size_t cap = 0;

	*text = NULL;
	*len = 0;
	if (fp == NULL)
		return err_set_errno(e, "cannot open", path);
	for (;;) {
		size_t got;

		if (*len == cap) {
			char *nb;

			if (cap >= RT_DATA_MAX_BYTES) {
				fclose(fp);
				return err_set(e, ERR_LIMIT, "data file '%s' exceeds %zu "
					"bytes", path, RT_DATA_MAX_BYTES);
			}
			cap = cap ? 2 * cap : 65536;
			if ((nb = realloc(*text, cap)) == NULL) {
				fclose(fp);
				return err_set(e, ERR_NOMEM, "out of memory");
			}
			*text = nb;
		}
		got = fread(*text + *len, 1, cap - *len, fp);
		*len += got;
		if (got == 0)
			break;
	}
	if (ferror(fp)) {
		fclose(fp);
		return err_set_errno(e, "cannot read", path);
	}
	fclose(fp);
	return ERR_OK;
}

/*
 * A Radiance data file: the number of dimensions (1 to RT_DATA_MAXDIM),
 * then per dimension "begin end n" for n evenly spaced points, or
 * "0 0 n" (begin equal to end) followed by n monotonic points, then the
 * values, the last dimension varying fastest.
 */
int
rt_data_load(const char *path, const char *name, rt_data **out, err_rec *e)
{
	data_words w;
	char *text;
	size_t len;
	rt_data *d;
	double v;
	long total = 1, i;
	int k, rc;

	*out = NULL;
	if ((rc = read_whole(path, &text, &len, e)) != ERR_OK) {
		free(text);
		return rc;
	}
	w.p = text;
	w.end = text + len;
	w.name = name;
	w.e = e;
	if ((d = calloc(1, sizeof *d)) == NULL) {
		free(text);
		return err_set(e, ERR_NOMEM, "out of memory");
	}
	if ((rc = next_number(&w, "number of dimensions", &v)) != ERR_OK)
		goto fail;
	if (!(v >= 1 && v <= RT_DATA_MAXDIM && v == (int)v)) {
		rc = err_set(e, ERR_INPUT, "data file '%s': %g dimensions (1 to "
			"%d)", name, v, RT_DATA_MAXDIM);
		goto fail;
	}
	d->nd = (int)v;
	for (k = 0; k < d->nd; k++) {
		struct rt_data_dim *dm = &d->dim[k];
		double end, ne;

		if ((rc = next_number(&w, "dimension start", &dm->org)) != ERR_OK ||
		    (rc = next_number(&w, "dimension end", &end)) != ERR_OK ||
		    (rc = next_number(&w, "point count", &ne)) != ERR_OK)
			goto fail;
		if (!(ne >= 2 && ne <= RT_DATA_MAX_VALUES && ne == (long)ne) ||
		    total * (long)ne > RT_DATA_MAX_VALUES) {
			rc = err_set(e, ERR_INPUT, "data file '%s': dimension %d has "
				"%g points (2 or more, %ld values at most)", name, k + 1,
				ne, RT_DATA_MAX_VALUES);
			goto fail;
		}
		dm->ne = (int)ne;
		total *= dm->ne;
		dm->siz = end - dm->org;
		if (dm->siz != 0)
			continue;
		/* listed points, increasing or decreasing */
		if ((dm->p = malloc((size_t)dm->ne * sizeof *dm->p)) == NULL) {
			rc = err_set(e, ERR_NOMEM, "out of memory");
			goto fail;
		}
		for (i = 0; i < dm->ne; i++)
			if ((rc = next_number(&w, "point", &dm->p[i])) != ERR_OK)
				goto fail;
		for (i = 1; i < dm->ne; i++)
			if ((dm->p[i] > dm->p[i - 1]) != (dm->p[1] > dm->p[0]) ||
			    dm->p[i] == dm->p[i - 1]) {
				rc = err_set(e, ERR_INPUT, "data file '%s': the points "
					"of dimension %d are not monotonic", name, k + 1);
				goto fail;
			}
		dm->org = dm->p[0];
		dm->siz = dm->p[dm->ne - 1] - dm->p[0];
	}
	if ((d->val = malloc((size_t)total * sizeof *d->val)) == NULL) {
		rc = err_set(e, ERR_NOMEM, "out of memory");
		goto fail;
	}
	for (i = 0; i < total; i++)
		if ((rc = next_number(&w, "value", &d->val[i])) != ERR_OK)
			goto fail;
	if ((rc = next_number(&w, "end", &v)) == ERR_OK) {
		rc = err_set(e, ERR_INPUT, "data file '%s' has more than its %ld "
			"values", name, total);
		goto fail;
	}
	free(text);
	*out = d;
	return ERR_OK;
fail:
	free(text);
	rt_data_free(d);
	return rc;
}

/*
 * A picture as three 2-D data arrays (data.c's getpict): dimension 0 runs
 * up the picture, 1 across it, both from 0 to 1 along the shorter side
 * (the longer side reaches its aspect ratio), pixel centres at the evenly
 * spaced points; raw values, as Radiance stores them (the EXPOSURE of an
 * HDR file is multiplied back).
 */
int
rt_pict_load(const char *path, rt_data *out[3], err_rec *e)
{
	img_image im;
	img_read_info info;
	int k, rc, x, y;

	out[0] = out[1] = out[2] = NULL;
	memset(&im, 0, sizeof im);
	memset(&info, 0, sizeof info);
	if ((rc = img_read(path, &im, &info, e)) != ERR_OK)
		return rc;
	if (im.width < 2 || im.height < 2) {
		img_free(&im);
		img_read_info_free(&info);
		return err_set(e, ERR_INPUT, "picture '%s' is %d x %d: 2 x 2 "
			"pixels at least", path, im.width, im.height);
	}
	for (k = 0; k < 3; k++) {
		rt_data *d = calloc(1, sizeof *d);

		if (d == NULL || (d->val = malloc((size_t)im.width *
		    (size_t)im.height * sizeof *d->val)) == NULL) {
			free(d);
			rc = err_set(e, ERR_NOMEM, "out of memory");
			goto done;
		}
		out[k] = d;
		d->nd = 2;
		d->dim[0].ne = im.height;
		d->dim[1].ne = im.width;
		if (im.width <= im.height) {
			d->dim[0].siz = (double)im.height / im.width;
			d->dim[1].siz = 1;
		} else {
			d->dim[0].siz = 1;
			d->dim[1].siz = (double)im.width / im.height;
		}
		for (y = 0; y < im.height; y++)
			for (x = 0; x < im.width; x++)
				d->val[(size_t)y * (size_t)im.width + (size_t)x] =
					(double)im.rgb[3 * ((size_t)(im.height - 1 - y) *
					(size_t)im.width + (size_t)x) + (size_t)k] *
					(info.format == IMG_FORMAT_HDR && info.exposure > 0 ?
					info.exposure : 1);
	}
	rc = ERR_OK;
done:
	img_free(&im);
	img_read_info_free(&info);
	if (rc != ERR_OK)
		for (k = 0; k < 3; k++) {
			rt_data_free(out[k]);
			out[k] = NULL;
		}
	return rc;
}

/*
 * Multilinear interpolation, dimension by dimension: beyond the points
 * the value extrapolates linearly for one more interval, then tapers off
 * harmonically to zero (data.c's rule).
 */
static double
interp(const rt_data *d, int k, const double *pt, const double *val,
	long stride)
{
	const struct rt_data_dim *dm = &d->dim[k];
	double x, c0, c1, y0, y1;
	int i;

	if (dm->p == NULL) {
		x = (pt[k] - dm->org) / dm->siz * (dm->ne - 1);
		i = (int)fmax(fmin(floor(x), dm->ne - 2), 0);
	} else {
		int lo = 0, hi = dm->ne - 1, up = dm->siz > 0;

		/* the interval of points holding pt[k], or the end one */
		while (hi - lo > 1) {
			int mid = (lo + hi) / 2;

			if ((pt[k] >= dm->p[mid]) == up)
				lo = mid;
			else
				hi = mid;
		}
		i = lo;
		x = i + (pt[k] - dm->p[i]) / (dm->p[i + 1] - dm->p[i]);
	}
	if (x > i + 2) {
		c0 = 1 / (i - 1 - x);
		c1 = -2 * c0;
	} else if (x < i - 1) {
		c1 = 1 / (x - i);
		c0 = -2 * c1;
	} else {
		c0 = i + 1 - x;
		c1 = x - i;
	}
	if (k == d->nd - 1) {
		y0 = val[i];
		y1 = val[i + 1];
	} else {
		long sub = stride / d->dim[k + 1].ne;

		y0 = c0 != 0 ? interp(d, k + 1, pt, val + i * stride, sub) : 0;
		y1 = c1 != 0 ? interp(d, k + 1, pt, val + (i + 1) * stride, sub) :
			0;
	}
	return c0 * y0 + c1 * y1;
}

double
rt_data_value(const rt_data *d, const double *pt)
{
	long stride = 1;
	int k;

	for (k = 1; k < d->nd; k++)
		stride *= d->dim[k].ne;
	return interp(d, 0, pt, d->val, stride);
}
