/*
 * img.c -- picture memory, format dispatch, atomic file replacement,
 * colour helpers and picture comparison.
 */
#include "image/img_int.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

int
img_check_size(long width, long height, const char *name, err_rec *e)
{
	if (width < 1 || height < 1)
		return err_set_at(e, ERR_INPUT, name, 0,
			"picture size %ld x %ld is empty", width, height);
	if (width > IMG_MAX_DIM || height > IMG_MAX_DIM
		|| width > IMG_MAX_PIXELS / height)
		return err_set_at(e, ERR_LIMIT, name, 0,
			"picture size %ld x %ld exceeds the limit of %d per side "
			"and %ld pixels", width, height, IMG_MAX_DIM,
			(long)IMG_MAX_PIXELS);
	return ERR_OK;
}

long
img_file_bytes(int fd)
{
	struct stat st;

	if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode) || st.st_size < 0)
		return -1;
	return st.st_size > LONG_MAX ? LONG_MAX : (long)st.st_size;
}

int
img_check_room(long width, long height, double need, long have,
	const char *name, err_rec *e)
{
	if (have >= 0 && need > (double)have)
		return err_set_at(e, ERR_INPUT, name, 0, "picture size %ld x %ld "
			"needs at least %.0f bytes of data, the file has %ld", width,
			height, need, have);
	return ERR_OK;
}

int
img_alloc(img_image *im, int width, int height, err_rec *e)
{
	size_t n;
	int rc;

	im->width = im->height = 0;
	im->rgb = NULL;
	if ((rc = img_check_size(width, height, NULL, e)) != ERR_OK)
		return rc;
	/* The caps keep 3 * w * h * sizeof(float) far below SIZE_MAX. */
	n = (size_t)width * (size_t)height;
	if (n > SIZE_MAX / (3 * sizeof(float)))
		return err_set(e, ERR_LIMIT, "picture too large");
	im->rgb = calloc(3 * n, sizeof(float));
	if (im->rgb == NULL)
		return err_set(e, ERR_NOMEM, "out of memory for a %d x %d picture",
			width, height);
	im->width = width;
	im->height = height;
	return ERR_OK;
}

void
img_free(img_image *im)
{
	if (im == NULL)
		return;
	free(im->rgb);
	im->rgb = NULL;
	im->width = im->height = 0;
}

void
img_write_opts_init(img_write_opts *opts)
{
	memset(opts, 0, sizeof *opts);
	opts->format = IMG_FORMAT_AUTO;
	opts->exposure = 1.0;
	opts->exr_pixel = IMG_EXR_HALF;
	opts->exr_compression = IMG_EXR_ZIP;
}

const char *
img_software(const img_write_opts *opts)
{
	return opts->software != NULL ? opts->software : "gonio";
}

static int
check_text_line(const char *line, const char *what, err_rec *e)
{
	if (line == NULL || line[0] == '\0')
		return err_set(e, ERR_INPUT, "empty %s", what);
	if (strpbrk(line, "\n\r") != NULL)
		return err_set(e, ERR_INPUT, "%s '%.60s' contains a line break",
			what, line);
	if (strncmp(line, "FORMAT=", 7) == 0)
		return err_set(e, ERR_INPUT, "%s '%.60s' would redefine the "
			"picture format", what, line);
	return ERR_OK;
}

int
img_check_write(const char *name, const img_image *im,
	const img_write_opts *opts, err_rec *e)
{
	size_t i, n;
	int rc;

	if (im == NULL || im->rgb == NULL)
		return err_set(e, ERR_INPUT, "no picture to write to '%s'", name);
	if ((rc = img_check_size(im->width, im->height, name, e)) != ERR_OK)
		return rc;
	if (!(opts->exposure > 0) || !isfinite(opts->exposure))
		return err_set(e, ERR_INPUT, "exposure factor %g is not positive "
			"and finite", opts->exposure);
	if (opts->n_header_lines > 0 && opts->header_lines == NULL)
		return err_set(e, ERR_INPUT, "missing header lines");
	for (i = 0; i < opts->n_header_lines; i++)
		if ((rc = check_text_line(opts->header_lines[i], "header line",
			e)) != ERR_OK)
			return rc;
	if (opts->software != NULL
		&& (rc = check_text_line(opts->software, "software name", e))
			!= ERR_OK)
		return rc;
	n = (size_t)im->width * (size_t)im->height;
	for (i = 0; i < 3 * n; i++)
		if (!isfinite(im->rgb[i])) {
			size_t p = i / 3;
			return err_set(e, ERR_INPUT, "pixel (%zu, %zu) of '%s' is "
				"not finite (%s channel)", p % (size_t)im->width,
				p / (size_t)im->width, name, i % 3 == 0 ? "red" :
				i % 3 == 1 ? "green" : "blue");
		}
	return ERR_OK;
}

/* Check the picture and write it with w into af (opts NULL: defaults). */
static int
write_into(afile *af, const char *path, const img_image *im,
	const img_write_opts *opts, img_file_writer w, err_rec *e)
{
	img_write_opts defaults;
	int rc;

	if (opts == NULL) {
		img_write_opts_init(&defaults);
		opts = &defaults;
	}
	if ((rc = img_check_write(path, im, opts, e)) != ERR_OK)
		return rc;
	return w(af, path, im, opts, e);
}

int
img_write_file(const char *path, const img_image *im,
	const img_write_opts *opts, img_file_writer w, err_rec *e)
{
	afile t;
	int rc;

	if ((rc = afile_open(&t, path, e)) != ERR_OK)
		return rc;
	if ((rc = write_into(&t, path, im, opts, w, e)) != ERR_OK) {
		afile_abort(&t);
		return rc;
	}
	return afile_commit(&t, e);
}

char *
img_join_text(const img_write_opts *opts, err_rec *e)
{
	const char *sw = img_software(opts);
	size_t len = strlen("SOFTWARE=") + strlen(sw) + 40, i;
	char *text, *p;

	for (i = 0; i < opts->n_header_lines; i++)
		len += strlen(opts->header_lines[i]) + 1;
	if ((text = malloc(len)) == NULL) {
		err_set(e, ERR_NOMEM, "out of memory for header text");
		return NULL;
	}
	p = text;
	for (i = 0; i < opts->n_header_lines; i++) {
		size_t n = strlen(opts->header_lines[i]);
		memcpy(p, opts->header_lines[i], n);
		p += n;
		*p++ = '\n';
	}
	p += sprintf(p, "SOFTWARE=%s", sw);
	if (opts->exposure != 1.0)
		sprintf(p, "\nEXPOSURE=%.9g", opts->exposure);
	return text;
}

/* ---- format dispatch --------------------------------------------------- */

static int
suffix_is(const char *path, const char *suffix)
{
	size_t n = strlen(path), m = strlen(suffix), i;

	if (n < m)
		return 0;
	for (i = 0; i < m; i++) {
		char c = path[n - m + i];
		if (c >= 'A' && c <= 'Z')
			c = (char)(c - 'A' + 'a');
		if (c != suffix[i])
			return 0;
	}
	return 1;
}

/* The writer for opts->format or, when automatic, for path's suffix. */
static img_file_writer
choose_writer(const char *path, const img_write_opts *opts, err_rec *e)
{
	enum img_format f = opts != NULL ? opts->format : IMG_FORMAT_AUTO;

	if (f == IMG_FORMAT_AUTO) {
		if (suffix_is(path, ".hdr") || suffix_is(path, ".pic"))
			f = IMG_FORMAT_HDR;
		else if (suffix_is(path, ".exr"))
			f = IMG_FORMAT_EXR;
		else if (suffix_is(path, ".png"))
			f = IMG_FORMAT_PNG;
		else {
			err_set(e, ERR_INPUT, "cannot tell the picture format of '%s' "
				"(use .hdr, .pic, .exr or .png)", path);
			return NULL;
		}
	}
	switch (f) {
	case IMG_FORMAT_HDR:
		return img_hdr_write_af;
	case IMG_FORMAT_EXR:
		return img_exr_write_af;
	case IMG_FORMAT_PNG:
		return img_png_write_af;
	default:
		err_set(e, ERR_INPUT, "unknown picture format %d", (int)f);
		return NULL;
	}
}

int
img_write(const char *path, const img_image *im, const img_write_opts *opts,
	err_rec *e)
{
	img_file_writer w = choose_writer(path, opts, e);

	return w != NULL ? img_write_file(path, im, opts, w, e) : ERR_INPUT;
}

int
img_write_to(afile *af, const char *path, const img_image *im,
	const img_write_opts *opts, err_rec *e)
{
	img_file_writer w = choose_writer(path, opts, e);

	return w != NULL ? write_into(af, path, im, opts, w, e) : ERR_INPUT;
}

void
img_info_reset(img_read_info *info, enum img_format format)
{
	if (info == NULL)
		return;
	info->format = format;
	info->exposure = 1.0;
	info->text = NULL;
}

void
img_read_info_free(img_read_info *info)
{
	if (info == NULL)
		return;
	free(info->text);
	img_info_reset(info, IMG_FORMAT_AUTO);
}

int
img_read(const char *path, img_image *im, img_read_info *info, err_rec *e)
{
	static const unsigned char png_magic[8] = {
		0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'
	};
	static const unsigned char exr_magic[4] = { 0x76, 0x2f, 0x31, 0x01 };
	unsigned char head[8];
	size_t n;
	FILE *fp;

	im->width = im->height = 0;
	im->rgb = NULL;
	img_info_reset(info, IMG_FORMAT_AUTO);
	if ((fp = fopen(path, "rb")) == NULL)
		return err_set_errno(e, "cannot open", path);
	n = fread(head, 1, sizeof head, fp);
	if (ferror(fp)) {
		int rc = err_set_errno(e, "cannot read", path);
		fclose(fp);
		return rc;
	}
	fclose(fp);
	if (n >= 2 && head[0] == '#' && head[1] == '?')
		return img_read_hdr(path, im, info, e);
	if (n >= 4 && memcmp(head, exr_magic, 4) == 0)
		return img_read_exr(path, im, info, e);
	if (n == 8 && memcmp(head, png_magic, 8) == 0)
		return img_read_png(path, im, info, e);
	return err_set_at(e, ERR_INPUT, path, 0, "not a Radiance, OpenEXR or "
		"PNG picture");
}

/* ---- values ------------------------------------------------------------ */

double
img_srgb_encode(double linear)
{
	if (!(linear > 0))          /* also NaN */
		return 0;
	if (linear >= 1)
		return 1;
	if (linear <= 0.0031308)
		return 12.92 * linear;
	return 1.055 * pow(linear, 1 / 2.4) - 0.055;
}

double
img_srgb_decode(double v)
{
	if (!(v > 0))
		return 0;
	if (v >= 1)
		return 1;
	if (v <= 0.04045)
		return v / 12.92;
	return pow((v + 0.055) / 1.055, 2.4);
}

double
img_luminance(double r, double g, double b, enum img_lum_weights w)
{
	if (w == IMG_LUM_REC709)
		return 0.2126 * r + 0.7152 * g + 0.0722 * b;
	return 0.265 * r + 0.670 * g + 0.065 * b;
}

int
img_compare(const img_image *test, const img_image *ref,
	enum img_lum_weights weights, img_diff *diff, err_rec *e)
{
	size_t n, i;
	double sum_sq = 0, sum_lum = 0;

	memset(diff, 0, sizeof *diff);
	if (test->rgb == NULL || ref->rgb == NULL || test->width != ref->width
		|| test->height != ref->height)
		return err_set(e, ERR_INPUT, "cannot compare a %d x %d picture "
			"with a %d x %d one", test->width, test->height,
			ref->width, ref->height);
	n = (size_t)ref->width * (size_t)ref->height;
	for (i = 0; i < n; i++) {
		const float *a = test->rgb + 3 * i, *b = ref->rgb + 3 * i;
		int c;

		for (c = 0; c < 3; c++) {
			double d = fabs((double)a[c] - (double)b[c]);
			sum_sq += d * d;
			if (d > diff->max_abs || isnan(d)) {
				diff->max_abs = d;
				diff->max_x = (int)(i % (size_t)ref->width);
				diff->max_y = (int)(i / (size_t)ref->width);
			}
		}
		sum_lum += img_luminance((double)b[0], (double)b[1], (double)b[2],
			weights);
	}
	diff->rmse = sqrt(sum_sq / (3.0 * (double)n));
	diff->mean_lum = sum_lum / (double)n;
	if (diff->mean_lum > 0) {
		diff->rel_rmse = diff->rmse / diff->mean_lum;
		diff->rel_max = diff->max_abs / diff->mean_lum;
	} else {
		diff->rel_rmse = diff->rmse > 0 ? HUGE_VAL : 0;
		diff->rel_max = diff->max_abs > 0 ? HUGE_VAL : 0;
	}
	return ERR_OK;
}
