/*
 * img.h -- pictures in memory and on disk: Radiance HDR, OpenEXR, PNG.
 *
 * An img_image holds linear radiance (W/sr/m^2 per channel) as float RGB
 * triples, row by row, row 0 at the top:
 *
 *	pixel (x, y) is im.rgb[3 * ((size_t)y * im.width + x) + c], c = 0 R, 1 G, 2 B
 *
 * Every call returns ERR_OK (0) or a negative err_status and, when given an
 * err_rec, explains the failure there (with the file name for file I/O).
 * Nothing here prints, exits or keeps global state.
 *
 * Memory
 *	img_alloc(&im, w, h, e)   zeroed w x h picture; ERR_INPUT for w or h < 1,
 *	                          ERR_LIMIT beyond IMG_MAX_DIM per side or
 *	                          IMG_MAX_PIXELS in all, ERR_NOMEM.
 *	img_free(&im)             release and reset to an empty picture; safe to
 *	                          call twice or on a zero-initialised img_image.
 *
 * Writing
 *	img_write(path, im, opts, e) picks the format from opts->format, or, for
 *	IMG_FORMAT_AUTO, from the suffix of path (.hdr or .pic, .exr, .png; case
 *	ignored); any other suffix is ERR_INPUT.  opts may be NULL for defaults;
 *	otherwise start from img_write_opts_init().  All writers write a
 *	temporary file beside path and rename it over path only when everything
 *	succeeded; on failure the temporary is removed and an existing path is
 *	left as it was.  A folder that is missing or not writable is
 *	ERR_SYSTEM.  Every pixel must be finite: a NaN or infinity is
 *	ERR_INPUT naming the pixel, and nothing is written.
 *
 *	img_write_opts:
 *	  header_lines, n_header_lines  text lines describing the picture: the
 *	      renderer passes its command line and "VIEW= -vtv ...".  They must
 *	      be non-empty, without newlines, and not start with "FORMAT="
 *	      (ERR_INPUT otherwise).  HDR: header lines as given.  EXR: the
 *	      "comments" string attribute, lines joined by newlines (with the
 *	      SOFTWARE= line last).  PNG: one "Comment" text chunk each.
 *	  software  the SOFTWARE= value (HDR), also the PNG "Software" text; NULL
 *	      gives "gonio".
 *	  exposure  factor > 0 (default 1).  PNG: pixels are multiplied by it
 *	      before the sRGB transfer (tools expose it as -e).  HDR: pixels are
 *	      multiplied by it and "EXPOSURE=<factor>" goes into the header, so
 *	      Radiance tools (and img_read) recover radiance by dividing.  EXR:
 *	      pixels are multiplied by it and "EXPOSURE=<factor>" ends the
 *	      comments; OpenEXR has no attribute readers divide by, so img_read
 *	      returns the pixels as stored (exposure 1).
 *	  exr_pixel        IMG_EXR_HALF (default) or IMG_EXR_FLOAT.  Half output
 *	      saturates magnitudes above 65504 (the largest half) instead of
 *	      turning them into infinities.
 *	  exr_compression  IMG_EXR_ZIP (default), IMG_EXR_PIZ or IMG_EXR_NONE.
 *
 *	HDR: "#?RADIANCE", the header lines, SOFTWARE=, FORMAT=32-bit_rle_rgbe,
 *	"PRIMARIES= 0.6400 0.3300 0.3000 0.6000 0.1500 0.0600 0.3127 0.3290"
 *	(sRGB primaries, D65 white, as the EXR and PNG writers label theirs),
 *	EXPOSURE= when not 1, a blank line, "-Y h +X w", then scanlines top
 *	first: new-style run-length encoded for 8 <= w < 32768 (2, 2, w >> 8,
 *	w & 255, then the R, G, B and E planes as runs (128 + n, byte), n <= 127,
 *	and literals (n, n bytes), n <= 128), flat RGBE quadruples otherwise.
 *	RGBE: d = max(r, g, b) over the channels with negatives taken as 0;
 *	d <= 1e-32 gives 0 0 0 0; else with d = m 2^e (0.5 <= m < 1) the bytes
 *	are int(c m 256 / d) and e + 128.  d >= 2^127 does not fit the exponent
 *	byte and is ERR_INPUT.
 *	EXR: one scanline part, channels R, G, B (linear), increasing y, the
 *	Rec. 709 / sRGB primaries with D65 white in "chromaticities".
 *	PNG: 8-bit RGB, round(255 srgb(clamp(exposure L, 0, 1))) with the exact
 *	sRGB curve, sRGB + gAMA + cHRM chunks.
 *
 *	img_hdr_write_stream(fp, name, im, opts, e) writes an HDR picture to an
 *	open stream (a pipe, stdout); name is used in messages.  The caller owns
 *	fp and its closing; a partial picture may have been written on failure.
 *
 * Reading
 *	img_read(path, &im, &info, e) recognises the format by its first bytes
 *	and returns linear values: HDR pixels divided by the header's EXPOSURE
 *	(the product of all EXPOSURE lines), EXR R, G, B as float, PNG decoded
 *	through the inverse sRGB curve.  info may be NULL; otherwise it receives
 *	the format, the HDR exposure (1 elsewhere) and a malloc'd copy of the
 *	descriptive text (HDR header lines between the magic line and the blank
 *	line, EXR "comments", PNG text chunks; newline-separated), released with
 *	img_read_info_free().  On failure *im is left empty and info released.
 *	img_read_hdr, img_read_exr, img_read_png do the same for one format.
 *	img_hdr_read_stream(fp, name, ...) reads HDR from a stream.
 *
 *	EXR input: part 0 of a scanline file with R, G and B channels (others
 *	ignored, no subsampling), the data window as the picture.
 *	HDR input: any "#?" magic line, FORMAT= absent or exactly
 *	32-bit_rle_rgbe, resolution "-Y h +X w" only (other orientations are
 *	refused by name), flat, old-style run (1 1 1 n) and new-style RLE
 *	scanlines, mixed.  Truncated or corrupt input is ERR_INPUT, never an
 *	overread; sizes beyond the caps are ERR_LIMIT before any allocation,
 *	and pixel memory grows only as scanlines actually decode.
 *
 *	img_read_png8(path, &w, &h, &bytes, e) returns the 8-bit RGB samples
 *	(3 w h bytes, malloc'd, free() them) of any PNG libpng can expand to
 *	8-bit RGB, for tests that check exact encoded values.
 *
 * Values
 *	img_rgbe_encode(r, g, b, out) / img_rgbe_decode(in, rgb): one pixel as
 *	above; decode gives (byte + 0.5) 2^(E - 136), E = 0 giving 0.
 *	img_srgb_encode(L) / img_srgb_decode(V): the sRGB transfer, 12.92 L for
 *	L <= 0.0031308, 1.055 L^(1/2.4) - 0.055 above (input clamped to [0, 1]).
 *	img_luminance(r, g, b, weights): IMG_LUM_RADIANCE 0.265 R + 0.670 G +
 *	0.065 B (times IMG_WHITE_EFFICACY = 179 lm/W for cd/m^2 from a Radiance
 *	picture) or IMG_LUM_REC709 0.2126 R + 0.7152 G + 0.0722 B.
 *
 * Comparison (regression tests)
 *	img_compare(test, ref, weights, &diff, e): ERR_INPUT unless the sizes
 *	match.  diff.rmse is over all channels of all pixels, diff.max_abs the
 *	largest channel difference (at max_x, max_y), diff.mean_lum the mean
 *	luminance of ref, and rel_rmse, rel_max both divided by it (infinite
 *	when mean_lum is 0 and the pictures differ, 0 when they are equal).
 */
#ifndef GONIO_IMG_H
#define GONIO_IMG_H

#include <stddef.h>
#include <stdio.h>

#include "base/err.h"

/* Caps that keep a hostile header from asking for terabytes:
 * 65536 per side, 2^26 pixels (8192 x 8192, 805 MB of float RGB). */
#define IMG_MAX_DIM    65536
#define IMG_MAX_PIXELS (1L << 26)

/* Luminous efficacy Radiance uses for its "white" (lm/W). */
#define IMG_WHITE_EFFICACY 179.0

typedef struct img_image {
	int width, height;
	float *rgb;        /* 3 * width * height, rows top to bottom */
} img_image;

enum img_format {
	IMG_FORMAT_AUTO = 0,
	IMG_FORMAT_HDR,
	IMG_FORMAT_EXR,
	IMG_FORMAT_PNG
};

enum img_exr_pixel { IMG_EXR_HALF = 0, IMG_EXR_FLOAT };
enum img_exr_compression { IMG_EXR_ZIP = 0, IMG_EXR_PIZ, IMG_EXR_NONE };
enum img_lum_weights { IMG_LUM_RADIANCE = 0, IMG_LUM_REC709 };

typedef struct img_write_opts {
	enum img_format format;
	const char *const *header_lines;
	size_t n_header_lines;
	const char *software;
	double exposure;
	enum img_exr_pixel exr_pixel;
	enum img_exr_compression exr_compression;
} img_write_opts;

typedef struct img_read_info {
	enum img_format format;
	double exposure;
	char *text;
} img_read_info;

typedef struct img_diff {
	double rmse, max_abs;
	int max_x, max_y;
	double mean_lum;
	double rel_rmse, rel_max;
} img_diff;

int img_alloc(img_image *im, int width, int height, err_rec *e);
void img_free(img_image *im);

void img_write_opts_init(img_write_opts *opts);
int img_write(const char *path, const img_image *im,
	const img_write_opts *opts, err_rec *e);
/* The same into af, opened by the caller (an afile_batch, so that several
 * pictures land together); path picks the format.  No commit: on failure
 * the caller aborts. */
struct afile;
int img_write_to(struct afile *af, const char *path, const img_image *im,
	const img_write_opts *opts, err_rec *e);
int img_write_hdr(const char *path, const img_image *im,
	const img_write_opts *opts, err_rec *e);
int img_write_exr(const char *path, const img_image *im,
	const img_write_opts *opts, err_rec *e);
int img_write_png(const char *path, const img_image *im,
	const img_write_opts *opts, err_rec *e);
int img_hdr_write_stream(FILE *fp, const char *name, const img_image *im,
	const img_write_opts *opts, err_rec *e);

int img_read(const char *path, img_image *im, img_read_info *info,
	err_rec *e);
int img_read_hdr(const char *path, img_image *im, img_read_info *info,
	err_rec *e);
int img_read_exr(const char *path, img_image *im, img_read_info *info,
	err_rec *e);
int img_read_png(const char *path, img_image *im, img_read_info *info,
	err_rec *e);
int img_hdr_read_stream(FILE *fp, const char *name, img_image *im,
	img_read_info *info, err_rec *e);
int img_read_png8(const char *path, int *width, int *height,
	unsigned char **rgb, err_rec *e);
void img_read_info_free(img_read_info *info);

int img_rgbe_encode(float r, float g, float b, unsigned char out[4]);
void img_rgbe_decode(const unsigned char in[4], float rgb[3]);
double img_srgb_encode(double linear);
double img_srgb_decode(double encoded);
double img_luminance(double r, double g, double b, enum img_lum_weights w);

int img_compare(const img_image *test, const img_image *ref,
	enum img_lum_weights weights, img_diff *diff, err_rec *e);

#endif
