/*
 * img_hdr.c -- Radiance HDR (RGBE) pictures.
 *
 * Byte layout as described in the header img.h.  Writing uses new-style
 * run-length scanlines where the format allows them and flat ones
 * elsewhere; reading accepts flat, old-style runs and new-style RLE, and
 * bounds every count by the scanline so corrupt input cannot overrun.
 */
#include "image/img_int.h"

#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#define RLE_MIN_WIDTH 8
#define RLE_MAX_WIDTH 0x7fff
#define RLE_MAX_RUN 127       /* a run code is 128 + n, n >= 1 */
#define RLE_MAX_LITERAL 128   /* a literal code is n itself */
#define RLE_MIN_RUN 4         /* shorter repeats go into literals */
#define HDR_MAX_HEADER (1L << 20)
#define HDR_FORMAT "32-bit_rle_rgbe"

/* ---- pixels ------------------------------------------------------------ */

int
img_rgbe_encode(float r, float g, float b, unsigned char out[4])
{
	double c[3], d, scale;
	int i, ex;

	c[0] = (double)r;
	c[1] = (double)g;
	c[2] = (double)b;
	for (i = 0; i < 3; i++) {
		if (!isfinite(c[i]))
			return ERR_INPUT;
		if (c[i] < 0)
			c[i] = 0;
	}
	d = c[0] > c[1] ? c[0] : c[1];
	if (c[2] > d)
		d = c[2];
	if (d <= 1e-32) {
		memset(out, 0, 4);
		return ERR_OK;
	}
	scale = frexp(d, &ex) * 256.0 / d;
	if (ex > 127)                 /* the exponent byte would pass 255 */
		return ERR_INPUT;
	/* scale is an exact power of two, so c * scale < 256 for c <= d. */
	for (i = 0; i < 3; i++)
		out[i] = (unsigned char)(c[i] * scale);
	out[3] = (unsigned char)(ex + 128);
	return ERR_OK;
}

void
img_rgbe_decode(const unsigned char in[4], float rgb[3])
{
	double f;
	int i;

	if (in[3] == 0) {
		rgb[0] = rgb[1] = rgb[2] = 0;
		return;
	}
	f = ldexp(1.0, (int)in[3] - 136);
	for (i = 0; i < 3; i++)
		rgb[i] = (float)((in[i] + 0.5) * f);
}

/* ---- writing ----------------------------------------------------------- */

/* Length of the run of equal bytes at plane[i] (stride 4), at most max. */
static int
run_length(const unsigned char *plane, int i, int width, int max)
{
	int n = 1;

	while (i + n < width && n < max && plane[4 * (i + n)] == plane[4 * i])
		n++;
	return n;
}

/* One component plane (stride 4 through the RGBE row) as runs and literals;
 * returns the bytes put at out. */
static size_t
encode_plane(const unsigned char *plane, int width, unsigned char *out)
{
	size_t k = 0;
	int i = 0;

	while (i < width) {
		int n = run_length(plane, i, width, RLE_MAX_RUN), start;

		/* A short repeat is a run too when no literal would follow on
		 * from it: at the end of the plane or before a long run. */
		if (n >= RLE_MIN_RUN || (n >= 2 && (i + n == width
			|| run_length(plane, i + n, width, RLE_MIN_RUN)
				>= RLE_MIN_RUN))) {
			out[k++] = (unsigned char)(128 + n);
			out[k++] = plane[4 * i];
			i += n;
			continue;
		}
		start = i;
		while (i < width && i - start < RLE_MAX_LITERAL
			&& run_length(plane, i, width, RLE_MIN_RUN) < RLE_MIN_RUN)
			i++;
		out[k++] = (unsigned char)(i - start);
		for (; start < i; start++)
			out[k++] = plane[4 * start];
	}
	return k;
}

static int
encode_row(const img_image *im, int y, double exposure, unsigned char *row)
{
	const float *px = im->rgb + 3 * (size_t)y * (size_t)im->width;
	int x;

	for (x = 0; x < im->width; x++, px += 3) {
		float r = px[0], g = px[1], b = px[2];

		if (exposure != 1.0) {
			r = (float)((double)r * exposure);
			g = (float)((double)g * exposure);
			b = (float)((double)b * exposure);
		}
		if (img_rgbe_encode(r, g, b, row + 4 * x) != ERR_OK)
			return x;
	}
	return -1;
}

int
img_hdr_write_stream(FILE *fp, const char *name, const img_image *im,
	const img_write_opts *opts, err_rec *e)
{
	img_write_opts defaults;
	unsigned char *row = NULL, *out = NULL;
	int rc = ERR_OK, y, rle;
	size_t i, w;

	if (opts == NULL) {
		img_write_opts_init(&defaults);
		opts = &defaults;
	}
	if ((rc = img_check_write(name, im, opts, e)) != ERR_OK)
		return rc;
	w = (size_t)im->width;
	rle = im->width >= RLE_MIN_WIDTH && im->width <= RLE_MAX_WIDTH;
	row = malloc(4 * w);
	/* Worst case per plane: every 128 bytes a literal code, plus one. */
	out = malloc(4 + 4 * (w + w / RLE_MAX_LITERAL + 1));
	if (row == NULL || out == NULL) {
		rc = err_set(e, ERR_NOMEM, "out of memory writing '%s'", name);
		goto done;
	}

	fputs("#?RADIANCE\n", fp);
	for (i = 0; i < opts->n_header_lines; i++)
		fprintf(fp, "%s\n", opts->header_lines[i]);
	fprintf(fp, "SOFTWARE=%s\n", img_software(opts));
	fputs("FORMAT=" HDR_FORMAT "\n", fp);
	/* the pixels are linear sRGB, as the EXR and PNG writers say */
	fputs("PRIMARIES= " IMG_SRGB_PRIMARIES "\n", fp);
	if (opts->exposure != 1.0)
		fprintf(fp, "EXPOSURE=%.9g\n", opts->exposure);
	fprintf(fp, "\n-Y %d +X %d\n", im->height, im->width);

	for (y = 0; y < im->height; y++) {
		int bad = encode_row(im, y, opts->exposure, row);
		size_t k = 0;
		int c;

		if (bad >= 0) {
			rc = err_set(e, ERR_INPUT, "pixel (%d, %d) of '%s' is too "
				"bright for RGBE (%g)", bad, y, name,
				(double)im->rgb[3 * ((size_t)y * w + (size_t)bad)]);
			goto done;
		}
		if (rle) {
			out[k++] = 2;
			out[k++] = 2;
			out[k++] = (unsigned char)(im->width >> 8);
			out[k++] = (unsigned char)(im->width & 255);
			for (c = 0; c < 4; c++)
				k += encode_plane(row + c, im->width, out + k);
			fwrite(out, 1, k, fp);
		} else {
			/* A flat pixel never reads as a run marker (1 1 1 n): the
			 * largest channel of a non-zero pixel is at least 128. */
			fwrite(row, 4, w, fp);
		}
		if (ferror(fp))
			break;
	}
	/* Flush so a full disk or closed pipe is reported here, not lost in
	 * the stream's buffer. */
	if (fflush(fp) != 0 || ferror(fp))
		rc = err_set_errno(e, "cannot write", name);
done:
	free(row);
	free(out);
	return rc;
}

int
img_hdr_write_af(afile *af, const char *name, const img_image *im,
	const img_write_opts *opts, err_rec *e)
{
	return img_hdr_write_stream(af->fp, name, im, opts, e);
}

int
img_write_hdr(const char *path, const img_image *im,
	const img_write_opts *opts, err_rec *e)
{
	return img_write_file(path, im, opts, img_hdr_write_af, e);
}

/* ---- reading ----------------------------------------------------------- */

typedef struct hdr_reader {
	FILE *fp;
	const char *name;
	err_rec *e;
	char *line;          /* current header line */
	size_t line_cap;
	char *text;          /* header lines after the magic */
	size_t text_len, text_cap;
	long lineno;
	char word_buf[80];   /* the resolution line, split into words */
} hdr_reader;

/* Read one line without its newline; 0 ok, 1 end of file, < 0 error. */
static int
read_line(hdr_reader *r, size_t max)
{
	size_t n = 0;
	int c;

	r->lineno++;
	for (;;) {
		c = getc(r->fp);
		if (c == EOF) {
			if (ferror(r->fp))
				return err_set_errno(r->e, "cannot read", r->name);
			if (n == 0)
				return 1;
			return err_set_at(r->e, ERR_INPUT, r->name, r->lineno,
				"unexpected end of file in the header");
		}
		if (c == '\n')
			break;
		if (c == '\0')
			return err_set_at(r->e, ERR_INPUT, r->name, r->lineno,
				"NUL byte in the header");
		if (n + 1 >= max)
			return err_set_at(r->e, ERR_INPUT, r->name, r->lineno,
				"header line longer than %zu bytes", max);
		if (n + 1 >= r->line_cap) {
			size_t cap = r->line_cap < 128 ? 128 : 2 * r->line_cap;
			char *p = realloc(r->line, cap);
			if (p == NULL)
				return err_set(r->e, ERR_NOMEM, "out of memory");
			r->line = p;
			r->line_cap = cap;
		}
		r->line[n++] = (char)c;
	}
	if (r->line == NULL) {
		if ((r->line = malloc(1)) == NULL)
			return err_set(r->e, ERR_NOMEM, "out of memory");
		r->line_cap = 1;
	}
	r->line[n] = '\0';
	return 0;
}

static int
keep_line(hdr_reader *r)
{
	size_t n = strlen(r->line);

	if (r->text_len + n + 2 > r->text_cap) {
		size_t cap = 2 * (r->text_len + n + 2);
		char *p = realloc(r->text, cap);
		if (p == NULL)
			return err_set(r->e, ERR_NOMEM, "out of memory");
		r->text = p;
		r->text_cap = cap;
	}
	if (r->text_len > 0)
		r->text[r->text_len++] = '\n';
	memcpy(r->text + r->text_len, r->line, n + 1);
	r->text_len += n;
	return ERR_OK;
}

/* The value after "KEY=" without surrounding blanks: start and length. */
static const char *
header_value(const char *line, size_t keylen, size_t *len)
{
	const char *v = line + keylen, *end;

	while (*v == ' ' || *v == '\t')
		v++;
	end = v + strlen(v);
	while (end > v && (end[-1] == ' ' || end[-1] == '\t' || end[-1] == '\r'))
		end--;
	*len = (size_t)(end - v);
	return v;
}

static int
read_header(hdr_reader *r, double *exposure)
{
	long used = 0;
	int rc;

	*exposure = 1.0;
	rc = read_line(r, HDR_MAX_HEADER);
	if (rc == 1)
		return err_set_at(r->e, ERR_INPUT, r->name, 0, "empty file");
	if (rc < 0)
		return rc;
	if (strncmp(r->line, "#?", 2) != 0)
		return err_set_at(r->e, ERR_INPUT, r->name, 1, "not a Radiance "
			"picture (no '#?' magic line)");
	for (;;) {
		rc = read_line(r, (size_t)(HDR_MAX_HEADER - used));
		if (rc == 1)
			return err_set_at(r->e, ERR_INPUT, r->name, r->lineno,
				"unexpected end of file in the header");
		if (rc < 0)
			return rc;
		if (r->line[0] == '\0')
			return ERR_OK;
		used += (long)strlen(r->line) + 1;
		if (strncmp(r->line, "FORMAT=", 7) == 0) {
			size_t n;
			const char *v = header_value(r->line, 7, &n);

			if (n != strlen(HDR_FORMAT) || memcmp(v, HDR_FORMAT, n) != 0)
				return err_set_at(r->e, ERR_INPUT, r->name, r->lineno,
					"unsupported picture format '%.*s'",
					n > 60 ? 60 : (int)n, v);
		} else if (strncmp(r->line, "EXPOSURE=", 9) == 0) {
			size_t n;
			const char *v = header_value(r->line, 9, &n);
			char num[64], *end;
			double x = 0;

			if (n > 0 && n < sizeof num) {
				memcpy(num, v, n);
				num[n] = '\0';
				errno = 0;
				x = strtod(num, &end);
				if (end != num + n || errno != 0)
					x = 0;
			}
			if (!(x > 0) || !isfinite(x) || !isfinite(*exposure * x)
				|| !(*exposure * x > 0))
				return err_set_at(r->e, ERR_INPUT, r->name, r->lineno,
					"bad exposure '%.*s'", n > 60 ? 60 : (int)n, v);
			*exposure *= x;
		}
		if ((rc = keep_line(r)) != ERR_OK)
			return rc;
	}
}

/* A dimension: digits only; huge values saturate so the caps refuse them. */
static int
parse_dim(const char *s, long *out)
{
	long v = 0;
	int n = 0;

	for (; s[n] >= '0' && s[n] <= '9'; n++)
		if (v <= 100L * IMG_MAX_DIM)
			v = 10 * v + (s[n] - '0');
	if (n == 0 || s[n] != '\0')
		return -1;
	*out = v;
	return 0;
}

static int
read_resolution(hdr_reader *r, long *width, long *height)
{
	char *tok[4], *p;
	int rc, n = 0;

	rc = read_line(r, 80);
	if (rc == 1)
		return err_set_at(r->e, ERR_INPUT, r->name, r->lineno,
			"missing resolution line");
	if (rc < 0)
		return rc;
	/* Split a copy into blank-separated words; a fifth word is an error. */
	snprintf(r->word_buf, sizeof r->word_buf, "%s", r->line);
	for (p = r->word_buf; *p != '\0';) {
		while (*p == ' ' || *p == '\t')
			*p++ = '\0';
		if (*p == '\0')
			break;
		if (n == 4)
			goto bad;
		tok[n++] = p;
		while (*p != '\0' && *p != ' ' && *p != '\t')
			p++;
	}
	if (n != 4)
		goto bad;
	if (strcmp(tok[0], "-Y") != 0 || strcmp(tok[2], "+X") != 0) {
		int axes_ok = strlen(tok[0]) == 2 && strlen(tok[2]) == 2
			&& strchr("+-", tok[0][0]) != NULL
			&& strchr("+-", tok[2][0]) != NULL
			&& strchr("XY", tok[0][1]) != NULL
			&& strchr("XY", tok[2][1]) != NULL
			&& tok[0][1] != tok[2][1];
		if (axes_ok)
			return err_set_at(r->e, ERR_INPUT, r->name, r->lineno,
				"unsupported picture orientation '%s %s' (only "
				"'-Y +X' is read)", tok[0], tok[2]);
		goto bad;
	}
	if (parse_dim(tok[1], height) != 0 || parse_dim(tok[3], width) != 0)
		goto bad;
	/* the numbers as written: parse_dim saturates huge ones */
	if (*width > IMG_MAX_DIM || *height > IMG_MAX_DIM)
		return err_set_at(r->e, ERR_LIMIT, r->name, r->lineno, "picture "
			"size %.20s x %.20s exceeds the limit of %d per side",
			tok[3], tok[1], IMG_MAX_DIM);
	return img_check_size(*width, *height, r->name, r->e);
bad:
	return err_set_at(r->e, ERR_INPUT, r->name, r->lineno,
		"bad resolution line '%.40s'", r->line);
}

enum { SCAN_OK, SCAN_EOF, SCAN_OVERRUN, SCAN_LENGTH, SCAN_ORPHAN_RUN };

static int
get4(FILE *fp, unsigned char *p)
{
	int i, c;

	for (i = 0; i < 4; i++) {
		if ((c = getc(fp)) == EOF)
			return SCAN_EOF;
		p[i] = (unsigned char)c;
	}
	return SCAN_OK;
}

/* Flat pixels with old-style runs from x = start on. */
static int
read_flat(FILE *fp, long width, unsigned char *row, long x)
{
	int shift = 0;

	while (x < width) {
		unsigned char *p = row + 4 * x;

		if (get4(fp, p) != SCAN_OK)
			return SCAN_EOF;
		if (p[0] == 1 && p[1] == 1 && p[2] == 1) {
			/* Repeat the previous pixel; consecutive run pixels are
			 * successively higher bytes of the count. */
			uint32_t count = (uint32_t)p[3] << shift, k;

			if (x == 0)
				return SCAN_ORPHAN_RUN;
			if (shift > 16 || count > (uint32_t)(width - x))
				return SCAN_OVERRUN;
			for (k = 0; k < count; k++)
				memcpy(row + 4 * (x + (long)k), row + 4 * (x - 1), 4);
			x += (long)count;
			shift += 8;
		} else {
			x++;
			shift = 0;
		}
	}
	return SCAN_OK;
}

static int
read_scanline(FILE *fp, long width, unsigned char *row)
{
	unsigned char head[4];
	int plane;

	if (width < RLE_MIN_WIDTH || width > RLE_MAX_WIDTH)
		return read_flat(fp, width, row, 0);
	if (get4(fp, head) != SCAN_OK)
		return SCAN_EOF;
	if (head[0] != 2 || head[1] != 2 || (head[2] & 0x80) != 0) {
		memcpy(row, head, 4);
		return read_flat(fp, width, row, 1);
	}
	if (((long)head[2] << 8 | head[3]) != width)
		return SCAN_LENGTH;
	for (plane = 0; plane < 4; plane++) {
		long x = 0;

		while (x < width) {
			int code = getc(fp), value = 0;
			long n;

			if (code == EOF)
				return SCAN_EOF;
			if (code > 128) {
				n = code - 128;
				if ((value = getc(fp)) == EOF)
					return SCAN_EOF;
			} else {
				n = code;
			}
			if (n > width - x)
				return SCAN_OVERRUN;
			for (; n > 0; n--, x++) {
				if (code <= 128 && (value = getc(fp)) == EOF)
					return SCAN_EOF;
				row[4 * x + plane] = (unsigned char)value;
			}
		}
	}
	return SCAN_OK;
}

static int
read_pixels(hdr_reader *r, long width, long height, double exposure,
	img_image *im)
{
	static const char *const why[] = {
		"", "unexpected end of file", "run past the end of the scanline",
		"scanline length does not match the picture width",
		"run with no pixel before it",
	};
	unsigned char *row = malloc(4 * (size_t)width);
	float *pix = NULL;
	long y, cap_rows = 0;
	int rc = ERR_OK;

	if (row == NULL)
		return err_set(r->e, ERR_NOMEM, "out of memory reading '%s'",
			r->name);
	for (y = 0; y < height; y++) {
		int s = read_scanline(r->fp, width, row);
		long x;

		if (s != SCAN_OK) {
			if (s == SCAN_EOF && ferror(r->fp))
				rc = err_set_errno(r->e, "cannot read", r->name);
			else
				rc = err_set_at(r->e, ERR_INPUT, r->name, 0, "scanline "
					"%ld of %ld: %s", y, height, why[s]);
			break;
		}
		/* Memory grows with the data actually present, so a huge
		 * resolution on a short file costs nothing. */
		if (y == cap_rows) {
			long rows = cap_rows == 0 ? 16 : 2 * cap_rows;
			float *p;

			if (rows > height)
				rows = height;
			p = realloc(pix, 3 * sizeof(float) * (size_t)width
				* (size_t)rows);
			if (p == NULL) {
				rc = err_set(r->e, ERR_NOMEM, "out of memory reading "
					"'%s'", r->name);
				break;
			}
			pix = p;
			cap_rows = rows;
		}
		for (x = 0; x < width; x++) {
			float *px = pix + 3 * ((size_t)y * (size_t)width + (size_t)x);

			img_rgbe_decode(row + 4 * x, px);
			if (exposure != 1.0) {
				px[0] = (float)((double)px[0] / exposure);
				px[1] = (float)((double)px[1] / exposure);
				px[2] = (float)((double)px[2] / exposure);
			}
		}
	}
	free(row);
	if (rc != ERR_OK) {
		free(pix);
		return rc;
	}
	im->width = (int)width;
	im->height = (int)height;
	im->rgb = pix;
	return ERR_OK;
}

int
img_hdr_read_stream(FILE *fp, const char *name, img_image *im,
	img_read_info *info, err_rec *e)
{
	hdr_reader r;
	double exposure = 1.0;
	long width = 0, height = 0;
	int rc;

	im->width = im->height = 0;
	im->rgb = NULL;
	img_info_reset(info, IMG_FORMAT_HDR);
	memset(&r, 0, sizeof r);
	r.fp = fp;
	r.name = name;
	r.e = e;
	if ((rc = read_header(&r, &exposure)) == ERR_OK
		&& (rc = read_resolution(&r, &width, &height)) == ERR_OK)
		rc = read_pixels(&r, width, height, exposure, im);
	free(r.line);
	if (rc != ERR_OK || info == NULL) {
		free(r.text);
		return rc;
	}
	info->exposure = exposure;
	info->text = r.text;
	if (info->text == NULL && (info->text = calloc(1, 1)) == NULL) {
		img_free(im);
		return err_set(e, ERR_NOMEM, "out of memory");
	}
	return ERR_OK;
}

int
img_read_hdr(const char *path, img_image *im, img_read_info *info,
	err_rec *e)
{
	FILE *fp = fopen(path, "rb");
	int rc;

	if (fp == NULL) {
		im->width = im->height = 0;
		im->rgb = NULL;
		img_info_reset(info, IMG_FORMAT_HDR);
		return err_set_errno(e, "cannot open", path);
	}
	rc = img_hdr_read_stream(fp, path, im, info, e);
	fclose(fp);
	return rc;
}
