/*
 * img_png.c -- 8-bit sRGB PNG through libpng.
 *
 * libpng reports errors by longjmp.  Each libpng session below creates
 * everything it may need to release before setjmp, and the only objects
 * assigned after it are volatile, so the recovery path sees their current
 * values and frees exactly what exists.
 */
#include "image/img_int.h"

#include <errno.h>
#include <math.h>
#include <png.h>
#include <setjmp.h>
#include <stdlib.h>
#include <string.h>

typedef struct png_io {
	FILE *fp;
	int io_errno;        /* errno of a failed write, 0 otherwise */
	char msg[200];       /* libpng's message */
} png_io;

static void
on_png_error(png_structp png, png_const_charp msg)
{
	png_io *io = png_get_error_ptr(png);

	snprintf(io->msg, sizeof io->msg, "%s", msg);
	png_longjmp(png, 1);
}

static void
on_png_warning(png_structp png, png_const_charp msg)
{
	(void)png;
	(void)msg;           /* library code stays silent */
}

static void
write_data(png_structp png, png_bytep data, size_t len)
{
	png_io *io = png_get_io_ptr(png);

	if (fwrite(data, 1, len, io->fp) != len) {
		io->io_errno = errno != 0 ? errno : EIO;
		png_error(png, "write failed");
	}
}

static void
flush_data(png_structp png)
{
	png_io *io = png_get_io_ptr(png);

	if (fflush(io->fp) != 0) {
		io->io_errno = errno != 0 ? errno : EIO;
		png_error(png, "write failed");
	}
}

/* Reading through stdio ourselves, so a short file says so. */
static void
read_data(png_structp png, png_bytep data, size_t len)
{
	png_io *io = png_get_io_ptr(png);
	if (fread(data, 1, len, io->fp) != len) {
		if (ferror(io->fp)) {
			io->io_errno = errno != 0 ? errno : EIO;
			png_error(png, "read error");
		}
		png_error(png, "the file ends early");
	}
}

/*
 * Walk the chunk headers of a regular file (fp after the signature, size
 * its length) and refuse a chunk that runs past the end: libpng allocates
 * an ancillary chunk's declared length before reading it.  Leaves fp after
 * the signature again.
 */
static int
png_check_chunks(FILE *fp, long size, const char *path, err_rec *e)
{
	long at = 8;

	while (at < size) {
		unsigned char h[8];
		unsigned long len;
		char name[5];
		int i;

		if (size - at < 8 || fread(h, 1, 8, fp) != 8)
			break;          /* libpng reports the short chunk */
		len = (unsigned long)h[0] << 24 | (unsigned long)h[1] << 16 |
			(unsigned long)h[2] << 8 | h[3];
		for (i = 0; i < 4; i++)
			name[i] = h[4 + i] >= 'A' && h[4 + i] <= 'z' ? (char)h[4 + i]
				: '?';
		name[4] = '\0';
		if (len + 12 > (unsigned long)(size - at))
			return err_set_at(e, ERR_INPUT, path, 0, "bad PNG: %s chunk of "
				"%lu bytes is longer than the rest of the file (%ld "
				"bytes)", name, len, size - at - 8);
		at += 12 + (long)len;
		if (memcmp(name, "IEND", 4) == 0 || fseek(fp, at, SEEK_SET) != 0)
			break;
	}
	if (fseek(fp, 8, SEEK_SET) != 0)
		return err_set_errno(e, "cannot read", path);
	return ERR_OK;
}

/*
 * The least deflate output an 8-bit-or-less w x h PNG holds: its rows,
 * each a filter byte and the packed pixels; deflate expands at most 1032
 * times, so a file of fewer than a 1032nd of that cannot be one.
 */
static double
png_least_bytes(png_uint_32 w, png_uint_32 h, int bit_depth, int color_type)
{
	int channels = color_type == PNG_COLOR_TYPE_RGB ? 3 :
		color_type == PNG_COLOR_TYPE_RGB_ALPHA ? 4 :
		color_type == PNG_COLOR_TYPE_GRAY_ALPHA ? 2 : 1;
	double row = 1.0 + ceil((double)w * channels * bit_depth / 8.0);

	return row * (double)h / 1032.0;
}

static int
write_png_stream(FILE *fp, const char *name, const img_image *im,
	const img_write_opts *opts, err_rec *e)
{
	size_t w = (size_t)im->width, ntext = opts->n_header_lines + 1, i;
	unsigned char *row = malloc(3 * w);
	png_text *text = calloc(ntext, sizeof *text);
	png_structp png = NULL;
	png_infop info = NULL;
	png_io io;
	int y;

	memset(&io, 0, sizeof io);
	io.fp = fp;
	if (row == NULL || text == NULL
		|| (png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &io,
			on_png_error, on_png_warning)) == NULL
		|| (info = png_create_info_struct(png)) == NULL) {
		png_destroy_write_struct(&png, NULL);
		free(row);
		free(text);
		return err_set(e, ERR_NOMEM, "out of memory writing '%s'", name);
	}
	if (setjmp(png_jmpbuf(png))) {
		png_destroy_write_struct(&png, &info);
		free(row);
		free(text);
		if (io.io_errno != 0) {
			errno = io.io_errno;
			return err_set_errno(e, "cannot write", name);
		}
		return err_set(e, ERR_SYSTEM, "cannot write '%s': %s", name, io.msg);
	}
	png_set_write_fn(png, &io, write_data, flush_data);
	png_set_IHDR(png, info, (png_uint_32)im->width, (png_uint_32)im->height,
		8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
		PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
	/* sRGB, plus gAMA and cHRM for readers that ignore sRGB. */
	png_set_sRGB_gAMA_and_cHRM(png, info, PNG_sRGB_INTENT_PERCEPTUAL);
	text[0].compression = PNG_TEXT_COMPRESSION_NONE;
	text[0].key = (png_charp)"Software";
	text[0].text = (png_charp)img_software(opts);
	for (i = 1; i < ntext; i++) {
		text[i].compression = PNG_TEXT_COMPRESSION_NONE;
		text[i].key = (png_charp)"Comment";
		text[i].text = (png_charp)opts->header_lines[i - 1];
	}
	png_set_text(png, info, text, (int)ntext);
	png_write_info(png, info);
	for (y = 0; y < im->height; y++) {
		const float *px = im->rgb + 3 * (size_t)y * w;

		for (i = 0; i < 3 * w; i++) {
			double v = img_srgb_encode(opts->exposure * (double)px[i]);
			row[i] = (unsigned char)floor(255.0 * v + 0.5);
		}
		png_write_row(png, row);
	}
	png_write_end(png, info);
	png_destroy_write_struct(&png, &info);
	free(row);
	free(text);
	return ERR_OK;
}

int
img_png_write_af(afile *af, const char *name, const img_image *im,
	const img_write_opts *opts, err_rec *e)
{
	return write_png_stream(af->fp, name, im, opts, e);
}

int
img_write_png(const char *path, const img_image *im,
	const img_write_opts *opts, err_rec *e)
{
	return img_write_file(path, im, opts, img_png_write_af, e);
}

/* ---- reading ----------------------------------------------------------- */

static char *
join_png_text(png_structp png, png_infop info)
{
	png_textp t = NULL;
	int n = png_get_text(png, info, &t, NULL), i;
	size_t len = 1;
	char *s, *p;

	for (i = 0; i < n; i++)
		len += strlen(t[i].key) + strlen(t[i].text) + 12;
	if ((s = malloc(len)) == NULL)
		return NULL;
	p = s;
	*p = '\0';
	for (i = 0; i < n; i++) {
		if (p != s)
			*p++ = '\n';
		if (strcmp(t[i].key, "Software") == 0)
			p += sprintf(p, "SOFTWARE=%s", t[i].text);
		else if (strcmp(t[i].key, "Comment") == 0)
			p += sprintf(p, "%s", t[i].text);
		else
			p += sprintf(p, "%s: %s", t[i].key, t[i].text);
	}
	return s;
}

static int
read_png(const char *path, int *width, int *height, unsigned char **rgb,
	char **text_out, err_rec *e)
{
	unsigned char sig[8];
	unsigned char *volatile pixels = NULL;
	char *volatile text = NULL;
	png_structp png = NULL;
	png_infop info = NULL;
	png_uint_32 w, h;
	png_io io;
	int rc = ERR_OK, passes, pass, bit_depth, color_type;
	long size;
	size_t y;
	FILE *fp;

	*width = *height = 0;
	*rgb = NULL;
	if (text_out != NULL)
		*text_out = NULL;
	if ((fp = fopen(path, "rb")) == NULL)
		return err_set_errno(e, "cannot open", path);
	if (fread(sig, 1, 8, fp) != 8 || png_sig_cmp(sig, 0, 8) != 0) {
		fclose(fp);
		return err_set_at(e, ERR_INPUT, path, 0, "not a PNG file");
	}
	size = img_file_bytes(fileno(fp));
	if (size >= 0 && (rc = png_check_chunks(fp, size, path, e)) != ERR_OK) {
		fclose(fp);
		return rc;
	}
	memset(&io, 0, sizeof io);
	io.fp = fp;
	if ((png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &io,
			on_png_error, on_png_warning)) == NULL
		|| (info = png_create_info_struct(png)) == NULL) {
		png_destroy_read_struct(&png, NULL, NULL);
		fclose(fp);
		return err_set(e, ERR_NOMEM, "out of memory reading '%s'", path);
	}
	if (setjmp(png_jmpbuf(png))) {
		png_destroy_read_struct(&png, &info, NULL);
		free(pixels);
		free(text);
		fclose(fp);
		if (io.io_errno != 0) {
			errno = io.io_errno;
			return err_set_errno(e, "cannot read", path);
		}
		return err_set_at(e, ERR_INPUT, path, 0, "bad PNG: %s", io.msg);
	}
	png_set_read_fn(png, &io, read_data);
	png_set_sig_bytes(png, 8);
	png_set_user_limits(png, IMG_MAX_DIM, IMG_MAX_DIM);
	/* No chunk can hold more than the file; a pipe gets libpng's 8 MB.
	 * Few ancillary chunks are kept (our own files have a handful). */
	png_set_chunk_malloc_max(png, size > 0 ? (png_alloc_size_t)size :
		(png_alloc_size_t)8000000);
	png_set_chunk_cache_max(png, 256);
	png_read_info(png, info);
	png_get_IHDR(png, info, &w, &h, &bit_depth, &color_type, NULL, NULL,
		NULL);
	if ((rc = img_check_size((long)w, (long)h, path, e)) != ERR_OK ||
	    (rc = img_check_room((long)w, (long)h, png_least_bytes(w, h,
		bit_depth, color_type), size, path, e)) != ERR_OK)
		goto done;
	png_set_expand(png);
	png_set_strip_16(png);
	png_set_strip_alpha(png);
	png_set_gray_to_rgb(png);
	passes = png_set_interlace_handling(png);
	png_read_update_info(png, info);
	if (png_get_rowbytes(png, info) != 3 * (size_t)w) {
		rc = err_set_at(e, ERR_INPUT, path, 0, "PNG layout (colour type "
			"%d, depth %d) does not expand to 8-bit RGB", color_type,
			bit_depth);
		goto done;
	}
	if ((pixels = malloc(3 * (size_t)w * (size_t)h)) == NULL) {
		rc = err_set(e, ERR_NOMEM, "out of memory reading '%s'", path);
		goto done;
	}
	for (pass = 0; pass < passes; pass++)
		for (y = 0; y < h; y++)
			png_read_row(png, pixels + 3 * (size_t)w * y, NULL);
	png_read_end(png, info);
	if (text_out != NULL && (text = join_png_text(png, info)) == NULL) {
		rc = err_set(e, ERR_NOMEM, "out of memory reading '%s'", path);
		goto done;
	}
done:
	png_destroy_read_struct(&png, &info, NULL);
	fclose(fp);
	if (rc != ERR_OK) {
		free(pixels);
		free(text);
		return rc;
	}
	*width = (int)w;
	*height = (int)h;
	*rgb = pixels;
	if (text_out != NULL)
		*text_out = text;
	return ERR_OK;
}

int
img_read_png8(const char *path, int *width, int *height, unsigned char **rgb,
	err_rec *e)
{
	return read_png(path, width, height, rgb, NULL, e);
}

int
img_read_png(const char *path, img_image *im, img_read_info *info,
	err_rec *e)
{
	unsigned char *bytes;
	char *text = NULL;
	float table[256];
	int w, h, rc, i;
	size_t k, n;

	im->width = im->height = 0;
	im->rgb = NULL;
	img_info_reset(info, IMG_FORMAT_PNG);
	rc = read_png(path, &w, &h, &bytes, info != NULL ? &text : NULL, e);
	if (rc != ERR_OK)
		return rc;
	if ((rc = img_alloc(im, w, h, e)) != ERR_OK) {
		free(bytes);
		free(text);
		return rc;
	}
	for (i = 0; i < 256; i++)
		table[i] = (float)img_srgb_decode(i / 255.0);
	n = 3 * (size_t)w * (size_t)h;
	for (k = 0; k < n; k++)
		im->rgb[k] = table[bytes[k]];
	free(bytes);
	if (info != NULL)
		info->text = text;
	return ERR_OK;
}
