/*
 * Tests of the picture module.  Oracles: the RGBE and sRGB definitions
 * worked by hand (bytes written out in the tests), an independent walk of
 * the RLE scanline grammar, the OpenEXR and libpng libraries reading back
 * what we wrote, and a table of malformed HDR files.
 */
#include "testutil.h"

#include <dirent.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <openexr.h>
#include <png.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <sys/stat.h>
#include <unistd.h>

#include "base/err.h"
#include "image/img.h"

/* ---- helpers ----------------------------------------------------------- */

typedef struct fixture {
	char dir[64];
} fixture;

static int
group_setup(void **state)
{
	static fixture fx;

	snprintf(fx.dir, sizeof fx.dir, "/tmp/test_image.XXXXXX");
	if (mkdtemp(fx.dir) == NULL)
		return -1;
	*state = &fx;
	return 0;
}

static int
group_teardown(void **state)
{
	fixture *fx = *state;
	DIR *d = opendir(fx->dir);
	struct dirent *de;
	char path[512];

	if (d == NULL)
		return -1;
	while ((de = readdir(d)) != NULL) {
		if (strcmp(de->d_name, ".") == 0 || strcmp(de->d_name, "..") == 0)
			continue;
		snprintf(path, sizeof path, "%s/%s", fx->dir, de->d_name);
		unlink(path);
	}
	closedir(d);
	return rmdir(fx->dir);
}

static const char *
path_in(void **state, const char *name)
{
	static char buf[512];
	fixture *fx = *state;

	snprintf(buf, sizeof buf, "%s/%s", fx->dir, name);
	return buf;
}

static int
count_entries(const char *dir)
{
	DIR *d = opendir(dir);
	struct dirent *de;
	int n = 0;

	assert_non_null(d);
	while ((de = readdir(d)) != NULL)
		if (strcmp(de->d_name, ".") != 0 && strcmp(de->d_name, "..") != 0)
			n++;
	closedir(d);
	return n;
}

static unsigned char *
slurp(const char *path, size_t *len)
{
	FILE *fp = fopen(path, "rb");
	unsigned char *buf;
	long n;

	assert_non_null(fp);
	assert_int_equal(fseek(fp, 0, SEEK_END), 0);
	n = ftell(fp);
	assert_true(n >= 0);
	rewind(fp);
	buf = malloc((size_t)n + 1);
	assert_non_null(buf);
	assert_int_equal(fread(buf, 1, (size_t)n, fp), (size_t)n);
	fclose(fp);
	*len = (size_t)n;
	return buf;
}

static void
spit(const char *path, const void *bytes, size_t len)
{
	FILE *fp = fopen(path, "wb");

	assert_non_null(fp);
	assert_int_equal(fwrite(bytes, 1, len, fp), len);
	assert_int_equal(fclose(fp), 0);
}

/* A small deterministic generator, independent of the C library. */
static unsigned long long rng_state = 88172645463325252ULL;

static double
rng_uniform(void)
{
	rng_state ^= rng_state << 13;
	rng_state ^= rng_state >> 7;
	rng_state ^= rng_state << 17;
	return (double)(rng_state >> 11) / 9007199254740992.0;
}

static void
set_px(img_image *im, int x, int y, float r, float g, float b)
{
	float *p = im->rgb + 3 * ((size_t)y * (size_t)im->width + (size_t)x);

	p[0] = r;
	p[1] = g;
	p[2] = b;
}

static const float *
px_at(const img_image *im, int x, int y)
{
	return im->rgb + 3 * ((size_t)y * (size_t)im->width + (size_t)x);
}

/* Random radiance over 20 orders of magnitude, with zeros and negatives. */
static void
fill_random(img_image *im)
{
	size_t i, n = 3 * (size_t)im->width * (size_t)im->height;

	for (i = 0; i < n; i++) {
		double u = rng_uniform();
		if (u < 0.05)
			im->rgb[i] = 0;
		else if (u < 0.08)
			im->rgb[i] = -(float)rng_uniform();
		else
			im->rgb[i] = (float)exp(46.0 * (rng_uniform() - 0.5));
	}
}

/* Check every channel is within RGBE precision: |got - want| <= max/256
 * with want the channel clamped at 0 and max the pixel's largest. */
static void
assert_within_rgbe(const img_image *got, const img_image *want)
{
	int x, y, c;

	assert_int_equal(got->width, want->width);
	assert_int_equal(got->height, want->height);
	for (y = 0; y < want->height; y++)
		for (x = 0; x < want->width; x++) {
			const float *a = px_at(got, x, y), *b = px_at(want, x, y);
			double m = 0, w[3];

			for (c = 0; c < 3; c++) {
				w[c] = b[c] > 0 ? (double)b[c] : 0;
				if (w[c] > m)
					m = w[c];
			}
			for (c = 0; c < 3; c++) {
				if (m <= 1e-32)
					assert_close((double)a[c], 0, 0, 0);
				else
					assert_close((double)a[c], w[c], m / 256 * (1 + 1e-6), 0);
			}
		}
}

static const char *const header_lines[] = {
	"rpict -vf view.vf -x 10 -y 1 scene.oct",
	"VIEW= -vtv -vp 0 0 1 -vd 0 1 0 -vu 0 0 1 -vh 45 -vv 45",
};

static void
test_opts(img_write_opts *o)
{
	img_write_opts_init(o);
	o->header_lines = header_lines;
	o->n_header_lines = 2;
	o->software = "gonio-test";
}

/* ---- RGBE values ------------------------------------------------------- */

static void
test_rgbe_encode_table(void **state)
{
	/* Worked by hand from radiance.md section 5: d = max, d = m 2^e,
	 * bytes int(c m 256 / d), e + 128. */
	static const struct {
		float r, g, b;
		unsigned char bytes[4];
	} cases[] = {
		{ 1, 1, 1, { 128, 128, 128, 129 } },
		{ 1, 0.5f, 0.25f, { 128, 64, 32, 129 } },
		{ 0.5f, 0.25f, 0.125f, { 128, 64, 32, 128 } },
		{ 3, 1, 0, { 192, 64, 0, 130 } },          /* 3 = 0.75 * 2^2 */
		{ 1, 0.3f, 0, { 128, 38, 0, 129 } },       /* 38.4 truncated */
		{ 0, 0, 0, { 0, 0, 0, 0 } },
		{ -1, 2, 0, { 0, 128, 0, 130 } },          /* negative -> 0 */
		{ -1, -2, -3, { 0, 0, 0, 0 } },
		{ 5e-33f, 0, 0, { 0, 0, 0, 0 } },          /* <= 1e-32 */
		{ 1e-30f, 0, 0, { 162, 0, 0, 29 } },       /* 0.6338 * 2^-99 */
		{ 0, 0, 0x1.8p126f, { 0, 0, 192, 255 } },  /* largest exponent */
	};
	size_t i;

	(void)state;
	for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
		unsigned char out[4] = { 7, 7, 7, 7 };

		assert_int_equal(img_rgbe_encode(cases[i].r, cases[i].g,
			cases[i].b, out), ERR_OK);
		assert_memory_equal(out, cases[i].bytes, 4);
	}
}

static void
test_rgbe_encode_refuses(void **state)
{
	unsigned char out[4];

	(void)state;
	assert_int_equal(img_rgbe_encode(NAN, 1, 1, out), ERR_INPUT);
	assert_int_equal(img_rgbe_encode(1, NAN, 1, out), ERR_INPUT);
	assert_int_equal(img_rgbe_encode(1, 1, -NAN, out), ERR_INPUT);
	assert_int_equal(img_rgbe_encode(INFINITY, 0, 0, out), ERR_INPUT);
	assert_int_equal(img_rgbe_encode(0, -INFINITY, 0, out), ERR_INPUT);
	/* 2^127 needs exponent byte 256. */
	assert_int_equal(img_rgbe_encode(0x1p127f, 0, 0, out), ERR_INPUT);
}

static void
test_rgbe_decode_table(void **state)
{
	static const struct {
		unsigned char bytes[4];
		double r, g, b;
	} cases[] = {
		{ { 128, 128, 128, 129 }, 128.5 / 128, 128.5 / 128, 128.5 / 128 },
		{ { 0, 0, 0, 0 }, 0, 0, 0 },
		{ { 255, 0, 1, 136 }, 255.5, 0.5, 1.5 },
		{ { 128, 64, 32, 128 }, 128.5 / 256, 64.5 / 256, 32.5 / 256 },
		{ { 200, 7, 0, 1 }, 200.5 * 0x1p-135, 7.5 * 0x1p-135, 0.5 * 0x1p-135 },
		{ { 10, 20, 30, 0 }, 0, 0, 0 },     /* E = 0 is zero */
	};
	size_t i;

	(void)state;
	for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
		float rgb[3];

		img_rgbe_decode(cases[i].bytes, rgb);
		assert_close((double)rgb[0], cases[i].r, 0, 1e-7);
		assert_close((double)rgb[1], cases[i].g, 0, 1e-7);
		assert_close((double)rgb[2], cases[i].b, 0, 1e-7);
	}
}

/* ---- HDR bytes --------------------------------------------------------- */

static const unsigned char tiny_rle_expected_pixels[] = {
	/* row 0 */
	0x02, 0x02, 0x00, 0x0a,
	0x8a, 0x80,                          /* R: 10 x 128 */
	0x01, 0x40, 0x89, 0x80,              /* G: 64, then 9 x 128 */
	0x01, 0x20, 0x89, 0x80,              /* B: 32, then 9 x 128 */
	0x02, 0x81, 0x82, 0x88, 0x81,        /* E: 129 130, then 8 x 129 */
	/* row 1: black */
	0x02, 0x02, 0x00, 0x0a,
	0x8a, 0x00, 0x8a, 0x00, 0x8a, 0x00, 0x8a, 0x00,
};

static void
make_tiny_rle(img_image *im)
{
	int x;

	assert_int_equal(img_alloc(im, 10, 2, NULL), ERR_OK);
	set_px(im, 0, 0, 1, 0.5f, 0.25f);       /* 128 64 32 129 */
	set_px(im, 1, 0, 2, 2, 2);              /* 128 128 128 130 */
	for (x = 2; x < 10; x++)
		set_px(im, x, 0, 1, 1, 1);      /* 128 128 128 129 */
}

static void
test_hdr_tiny_rle_bytes(void **state)
{
	static const char head[] =
		"#?RADIANCE\n"
		"rpict -vf view.vf -x 10 -y 1 scene.oct\n"
		"VIEW= -vtv -vp 0 0 1 -vd 0 1 0 -vu 0 0 1 -vh 45 -vv 45\n"
		"SOFTWARE=gonio-test\n"
		"FORMAT=32-bit_rle_rgbe\n"
		"PRIMARIES= 0.6400 0.3300 0.3000 0.6000 0.1500 0.0600 0.3127 "
		"0.3290\n"
		"\n"
		"-Y 2 +X 10\n";
	size_t hl = sizeof head - 1, n = 0, flen = 0;
	const char *path = path_in(state, "tiny.hdr");
	img_write_opts o;
	img_image im;
	char *buf = NULL;
	unsigned char *file;
	FILE *fp;
	err_rec e;

	make_tiny_rle(&im);
	test_opts(&o);
	fp = open_memstream(&buf, &n);
	assert_non_null(fp);
	assert_int_equal(img_hdr_write_stream(fp, "memory", &im, &o, &e), ERR_OK);
	assert_int_equal(fclose(fp), 0);
	assert_int_equal(n, hl + sizeof tiny_rle_expected_pixels);
	assert_memory_equal(buf, head, hl);
	assert_memory_equal(buf + hl, tiny_rle_expected_pixels,
		sizeof tiny_rle_expected_pixels);

	/* The file writer produces the same bytes. */
	assert_int_equal(img_write(path, &im, &o, &e), ERR_OK);
	file = slurp(path, &flen);
	assert_int_equal(flen, n);
	assert_memory_equal(file, buf, n);
	free(file);
	free(buf);
	img_free(&im);
}

static void
test_hdr_flat_small_bytes(void **state)
{
	static const char head[] =
		"#?RADIANCE\nSOFTWARE=gonio\nFORMAT=32-bit_rle_rgbe\n"
		"PRIMARIES= 0.6400 0.3300 0.3000 0.6000 0.1500 0.0600 0.3127 "
		"0.3290\n\n-Y 2 +X 3\n";
	static const unsigned char pixels[] = {
		128, 128, 128, 129,   0, 0, 0, 0,   128, 64, 32, 128,
		192, 64, 0, 130,      0, 128, 0, 130,   0, 0, 0, 0,
	};
	const char *path = path_in(state, "flat.hdr");
	size_t hl = sizeof head - 1, len;
	unsigned char *file;
	img_image im;
	err_rec e;

	(void)state;
	assert_int_equal(img_alloc(&im, 3, 2, NULL), ERR_OK);
	set_px(&im, 0, 0, 1, 1, 1);
	set_px(&im, 2, 0, 0.5f, 0.25f, 0.125f);
	set_px(&im, 0, 1, 3, 1, 0);
	set_px(&im, 1, 1, -1, 2, 0);
	set_px(&im, 2, 1, -1, -1, -1);
	assert_int_equal(img_write(path, &im, NULL, &e), ERR_OK);
	file = slurp(path, &len);
	assert_int_equal(len, hl + sizeof pixels);
	assert_memory_equal(file, head, hl);
	assert_memory_equal(file + hl, pixels, sizeof pixels);
	free(file);
	img_free(&im);
}

/* Walk one new-style scanline by the grammar alone: every code is a run
 * (129..255, one byte) or a literal (1..128 bytes), each plane adds up to
 * the width exactly.  Returns the bytes used, 0 if the grammar is broken. */
static size_t
walk_rle_scanline(const unsigned char *p, size_t avail, int width)
{
	size_t k = 4;
	int plane;

	if (avail < 4 || p[0] != 2 || p[1] != 2 || (p[2] << 8 | p[3]) != width)
		return 0;
	for (plane = 0; plane < 4; plane++) {
		int x = 0;
		while (x < width) {
			int code, n;
			if (k >= avail)
				return 0;
			code = p[k++];
			if (code > 128) {
				n = code - 128;
				k++;
			} else {
				n = code;
				if (n == 0)
					return 0;     /* legal but never written */
				k += (size_t)n;
			}
			x += n;
			if (x > width || k > avail)
				return 0;
		}
	}
	return k;
}

static size_t
header_length(const unsigned char *file, size_t len)
{
	size_t i;

	/* Up to and including the resolution line after the blank line. */
	for (i = 1; i < len; i++)
		if (file[i - 1] == '\n' && file[i] == '\n')
			break;
	for (i++; i < len && file[i] != '\n'; i++)
		;
	return i + 1;
}

static void
check_rle_grammar(const unsigned char *file, size_t len, int width,
	int height)
{
	size_t k = header_length(file, len);
	int y;

	for (y = 0; y < height; y++) {
		size_t used = walk_rle_scanline(file + k, len - k, width);
		assert_true(used > 0);
		k += used;
	}
	assert_int_equal(k, len);
}

static void
test_hdr_rle_flat_colour_small(void **state)
{
	const char *path = path_in(state, "flatcolour.hdr");
	img_image im, back;
	size_t len, i;
	unsigned char *file;
	err_rec e;

	assert_int_equal(img_alloc(&im, 256, 128, NULL), ERR_OK);
	for (i = 0; i < 256 * 128; i++) {
		im.rgb[3 * i] = 0.2f;
		im.rgb[3 * i + 1] = 0.4f;
		im.rgb[3 * i + 2] = 0.8f;
	}
	assert_int_equal(img_write(path, &im, NULL, &e), ERR_OK);
	file = slurp(path, &len);
	/* Each plane of 256 is three runs, 127 + 127 + 2: 4 + 4 * 6 bytes. */
	assert_int_equal(len, header_length(file, len) + 128 * 28);
	assert_true(len < 4 * 256 * 128 / 20);
	check_rle_grammar(file, len, 256, 128);
	assert_int_equal(img_read(path, &back, NULL, &e), ERR_OK);
	assert_within_rgbe(&back, &im);
	free(file);
	img_free(&back);
	img_free(&im);
}

static void
round_trip(void **state, int w, int h, int expect_rle)
{
	const char *path = path_in(state, "random.hdr");
	img_write_opts o;
	img_read_info info;
	img_image im, back;
	unsigned char *file;
	size_t len;
	err_rec e;

	assert_int_equal(img_alloc(&im, w, h, NULL), ERR_OK);
	fill_random(&im);
	test_opts(&o);
	assert_int_equal(img_write(path, &im, &o, &e), ERR_OK);
	file = slurp(path, &len);
	if (expect_rle)
		check_rle_grammar(file, len, w, h);
	else
		assert_int_equal(len, header_length(file, len) + 4 * (size_t)w
			* (size_t)h);
	free(file);
	assert_int_equal(img_read(path, &back, &info, &e), ERR_OK);
	assert_int_equal(info.format, IMG_FORMAT_HDR);
	assert_close(info.exposure, 1, 0, 0);
	assert_non_null(strstr(info.text, header_lines[0]));
	assert_non_null(strstr(info.text, header_lines[1]));
	assert_non_null(strstr(info.text, "SOFTWARE=gonio-test"));
	assert_non_null(strstr(info.text, "FORMAT=32-bit_rle_rgbe"));
	assert_within_rgbe(&back, &im);
	img_read_info_free(&info);
	img_free(&back);
	img_free(&im);
}

static void
test_hdr_round_trip_random(void **state)
{
	round_trip(state, 37, 23, 1);
	round_trip(state, 300, 4, 1);      /* long literals split at 128 */
	round_trip(state, 8, 3, 1);        /* smallest RLE width */
	round_trip(state, 7, 9, 0);        /* too narrow: flat */
	round_trip(state, 1, 5, 0);
	round_trip(state, 32767, 1, 1);    /* widest RLE */
	round_trip(state, 32768, 2, 0);    /* too wide: flat */
}

static void
test_hdr_exposure(void **state)
{
	const char *path = path_in(state, "exposure.hdr");
	img_write_opts o;
	img_read_info info;
	img_image im, back;
	unsigned char *file;
	size_t len;
	err_rec e;

	assert_int_equal(img_alloc(&im, 1, 1, NULL), ERR_OK);
	set_px(&im, 0, 0, 0.5f, 0.25f, 0.5f);
	img_write_opts_init(&o);
	o.exposure = 2;
	assert_int_equal(img_write(path, &im, &o, &e), ERR_OK);
	file = slurp(path, &len);
	assert_non_null(strstr((const char *)file, "\nEXPOSURE=2\n"));
	/* 2 * (0.5, 0.25, 0.5) = (1, 0.5, 1): 128 64 128 129. */
	assert_int_equal(file[len - 4], 128);
	assert_int_equal(file[len - 3], 64);
	assert_int_equal(file[len - 2], 128);
	assert_int_equal(file[len - 1], 129);
	free(file);
	assert_int_equal(img_read(path, &back, &info, &e), ERR_OK);
	assert_close(info.exposure, 2, 0, 0);
	assert_close((double)px_at(&back, 0, 0)[0], 128.5 / 128 / 2, 0, 1e-7);
	assert_close((double)px_at(&back, 0, 0)[1], 64.5 / 128 / 2, 0, 1e-7);
	img_read_info_free(&info);
	img_free(&back);
	img_free(&im);
}

/* Every HDR names its primaries (sRGB, D65: the EXR chromaticities); an
 * EXR with an exposure holds the pixels times it and says so in its
 * comments. */
static void
test_primaries_exr_exposure(void **state)
{
	char hdr[600], exr[600];
	img_write_opts o;
	img_read_info info;
	img_image im, back;
	unsigned char *file;
	size_t len;
	err_rec e;

	assert_int_equal(img_alloc(&im, 1, 1, NULL), ERR_OK);
	set_px(&im, 0, 0, 0.5f, 0.25f, 0.125f);
	snprintf(hdr, sizeof hdr, "%s", path_in(state, "prim.hdr"));
	snprintf(exr, sizeof exr, "%s", path_in(state, "exposed.exr"));
	img_write_opts_init(&o);
	assert_int_equal(img_write(hdr, &im, &o, &e), ERR_OK);
	file = slurp(hdr, &len);
	assert_non_null(strstr((const char *)file, "\nPRIMARIES= 0.6400 0.3300 "
		"0.3000 0.6000 0.1500 0.0600 0.3127 0.3290\n"));
	free(file);
	o.exposure = 4;
	assert_int_equal(img_write(exr, &im, &o, &e), ERR_OK);
	assert_int_equal(img_read(exr, &back, &info, &e), ERR_OK);
	assert_close(info.exposure, 1, 0, 0);
	assert_close((double)px_at(&back, 0, 0)[0], 2, 0, 0);
	assert_close((double)px_at(&back, 0, 0)[2], 0.5, 0, 0);
	assert_non_null(strstr(info.text, "\nEXPOSURE=4"));
	img_read_info_free(&info);
	img_free(&back);
	img_free(&im);
}

/* A picture written byte by byte: flat width 3 with an old-style run,
 * two EXPOSURE lines (their product counts). */
static void
test_hdr_read_handmade_flat(void **state)
{
	static const unsigned char file[] =
		"#?RADIANCE\n"
		"# made by hand\n"
		"FORMAT=32-bit_rle_rgbe\n"
		"EXPOSURE=0.5\n"
		"EXPOSURE= 4 \n"
		"\n"
		"-Y 2 +X 3\n"
		"\x80\x40\x20\x81" "\x01\x01\x01\x02"     /* row 0: p, run of 2 */
		"\x00\x00\x00\x00" "\xff\x00\x01\x88" "\x80\x80\x80\x7f";
	const char *path = path_in(state, "hand.hdr");
	img_read_info info;
	img_image im;
	err_rec e;
	int x;

	spit(path, file, sizeof file - 1);
	assert_int_equal(img_read(path, &im, &info, &e), ERR_OK);
	assert_int_equal(im.width, 3);
	assert_int_equal(im.height, 2);
	assert_close(info.exposure, 2, 0, 0);
	assert_non_null(strstr(info.text, "# made by hand"));
	for (x = 0; x < 3; x++) {
		assert_close((double)px_at(&im, x, 0)[0], 128.5 / 128 / 2, 0, 1e-7);
		assert_close((double)px_at(&im, x, 0)[1], 64.5 / 128 / 2, 0, 1e-7);
		assert_close((double)px_at(&im, x, 0)[2], 32.5 / 128 / 2, 0, 1e-7);
	}
	assert_close((double)px_at(&im, 0, 1)[0], 0, 0, 0);
	assert_close((double)px_at(&im, 1, 1)[0], 255.5 / 2, 0, 1e-7);
	assert_close((double)px_at(&im, 1, 1)[1], 0.5 / 2, 0, 1e-7);
	assert_close((double)px_at(&im, 1, 1)[2], 1.5 / 2, 0, 1e-7);
	assert_close((double)px_at(&im, 2, 1)[0], 128.5 * 0x1p-9 / 2, 0, 1e-7);
	img_read_info_free(&info);
	img_free(&im);
}

/* Width 8: row 0 new-style RLE with literals and runs, row 1 flat (the
 * format allows mixing), no FORMAT line at all. */
static void
test_hdr_read_handmade_rle(void **state)
{
	static const unsigned char file[] =
		"#?RGBE\n"
		"\n"
		"-Y 2 +X 8\n"
		"\x02\x02\x00\x08"
		"\x88\x80"                          /* R 8 x 128 */
		"\x03\x10\x20\x30" "\x85\x40"       /* G 16 32 48, 5 x 64 */
		"\x08\x00\x01\x02\x03\x04\x05\x06\x07"  /* B literal of 8 */
		"\x84\x81" "\x84\x82"               /* E 4 x 129, 4 x 130 */
		"\x80\x00\x00\x81" "\x01\x01\x01\x07";  /* flat: p + run 7 */
	const char *path = path_in(state, "handrle.hdr");
	img_image im;
	err_rec e;
	int x;

	spit(path, file, sizeof file - 1);
	assert_int_equal(img_read_hdr(path, &im, NULL, &e), ERR_OK);
	assert_int_equal(im.width, 8);
	for (x = 0; x < 8; x++) {
		double f = x < 4 ? 1.0 / 128 : 1.0 / 64;
		static const double g[8] = { 16, 32, 48, 64, 64, 64, 64, 64 };

		assert_close((double)px_at(&im, x, 0)[0], 128.5 * f, 0, 1e-7);
		assert_close((double)px_at(&im, x, 0)[1], (g[x] + 0.5) * f, 0, 1e-7);
		assert_close((double)px_at(&im, x, 0)[2], (x + 0.5) * f, 0, 1e-7);
		assert_close((double)px_at(&im, x, 1)[0], 128.5 / 128, 0, 1e-7);
		assert_close((double)px_at(&im, x, 1)[1], 0.5 / 128, 0, 1e-7);
	}
	img_free(&im);
}

static void
test_hdr_read_stream_memory(void **state)
{
	static const char file[] = "#?RADIANCE\n\n-Y 1 +X 1\n\x80\x80\x80\x81";
	img_image im;
	err_rec e;
	FILE *fp = fmemopen((void *)file, sizeof file - 1, "rb");

	(void)state;
	assert_non_null(fp);
	assert_int_equal(img_hdr_read_stream(fp, "memory", &im, NULL, &e),
		ERR_OK);
	fclose(fp);
	assert_close((double)im.rgb[0], 128.5 / 128, 0, 1e-7);
	img_free(&im);
}

static void
test_hdr_write_stream_error(void **state)
{
	FILE *fp = test_unwritable_stream();
	img_image im;
	err_rec e;

	(void)state;
	assert_int_equal(img_alloc(&im, 4, 4, NULL), ERR_OK);
	err_clear(&e);
	assert_int_equal(img_hdr_write_stream(fp, "full.hdr", &im, NULL, &e),
		ERR_SYSTEM);
	assert_non_null(strstr(e.msg, "full.hdr"));
	fclose(fp);
	img_free(&im);
}

/* ---- malformed HDR ----------------------------------------------------- */

#define B(s) s, sizeof s - 1

static void
test_hdr_malformed_table(void **state)
{
	static const struct {
		const char *what;
		const char *bytes;
		size_t len;
		int code;
		const char *msg;
	} cases[] = {
		{ "zero-length file", B(""), ERR_INPUT, "empty file" },
		{ "no magic", B("P6\n3 2\n255\n"), ERR_INPUT, "magic" },
		{ "magic only", B("#?RADIANCE\n"), ERR_INPUT, "end of file" },
		{ "truncated header", B("#?RADIANCE\nFORMAT=32-bit_rle_rgbe\nSOFT"),
			ERR_INPUT, "end of file" },
		{ "wrong FORMAT", B("#?RADIANCE\nFORMAT=32-bit_rle_xyze\n\n"
			"-Y 1 +X 1\n\x80\x80\x80\x81"), ERR_INPUT, "32-bit_rle_xyze" },
		{ "FORMAT with junk", B("#?RADIANCE\nFORMAT=32-bit_rle_rgbex\n\n"
			"-Y 1 +X 1\n\x80\x80\x80\x81"), ERR_INPUT, "format" },
		{ "NUL in header", B("#?RADIANCE\nA\0B\n\n-Y 1 +X 1\n"),
			ERR_INPUT, "NUL" },
		{ "bad exposure", B("#?RADIANCE\nEXPOSURE=abc\n\n-Y 1 +X 1\n"),
			ERR_INPUT, "exposure" },
		{ "negative exposure", B("#?RADIANCE\nEXPOSURE=-1\n\n-Y 1 +X 1\n"),
			ERR_INPUT, "exposure" },
		{ "zero exposure", B("#?RADIANCE\nEXPOSURE=0\n\n-Y 1 +X 1\n"),
			ERR_INPUT, "exposure" },
		{ "missing resolution", B("#?RADIANCE\n\n"), ERR_INPUT,
			"missing resolution" },
		{ "truncated resolution", B("#?RADIANCE\n\n-Y 2 +X"), ERR_INPUT,
			"end of file" },
		{ "garbage resolution", B("#?RADIANCE\n\nhello world\n"),
			ERR_INPUT, "resolution" },
		{ "flipped rows", B("#?RADIANCE\n\n+Y 1 +X 1\n\x80\x80\x80\x81"),
			ERR_INPUT, "orientation" },
		{ "mirrored", B("#?RADIANCE\n\n-Y 1 -X 1\n\x80\x80\x80\x81"),
			ERR_INPUT, "orientation" },
		{ "rotated", B("#?RADIANCE\n\n+X 1 -Y 1\n\x80\x80\x80\x81"),
			ERR_INPUT, "orientation" },
		{ "zero height", B("#?RADIANCE\n\n-Y 0 +X 4\n"), ERR_INPUT, "empty" },
		{ "negative width", B("#?RADIANCE\n\n-Y 2 +X -4\n"), ERR_INPUT,
			"resolution" },
		{ "trailing junk", B("#?RADIANCE\n\n-Y 1 +X 1 x\n\x80\x80\x80\x81"),
			ERR_INPUT, "resolution" },
		{ "absurd size", B("#?RADIANCE\n\n-Y 1000000000 +X 1000000000\n"),
			ERR_LIMIT, "size 1000000000 x 1000000000 exceeds the limit" },
		{ "too many digits", B("#?RADIANCE\n\n-Y 99999999999999999999999 "
			"+X 1\n"), ERR_LIMIT, "limit" },
		{ "too tall", B("#?RADIANCE\n\n-Y 70000 +X 10\n"), ERR_LIMIT,
			"limit" },
		{ "too many pixels", B("#?RADIANCE\n\n-Y 60000 +X 60000\n"),
			ERR_LIMIT, "limit" },
		{ "truncated flat data", B("#?RADIANCE\n\n-Y 2 +X 2\n"
			"\x80\x80\x80\x81\x80\x80"), ERR_INPUT, "end of file" },
		{ "no pixel data", B("#?RADIANCE\n\n-Y 3000 +X 3000\n"), ERR_INPUT,
			"scanline 0" },
		{ "truncated RLE", B("#?RADIANCE\n\n-Y 1 +X 8\n\x02\x02\x00\x08"
			"\x88\x80"), ERR_INPUT, "end of file" },
		{ "truncated RLE literal", B("#?RADIANCE\n\n-Y 1 +X 8\n"
			"\x02\x02\x00\x08\x08\x01\x02"), ERR_INPUT, "end of file" },
		{ "truncated RLE run value", B("#?RADIANCE\n\n-Y 1 +X 8\n"
			"\x02\x02\x00\x08\x88"), ERR_INPUT, "end of file" },
		{ "run past width", B("#?RADIANCE\n\n-Y 1 +X 8\n\x02\x02\x00\x08"
			"\x89\x80\x88\x80\x88\x80\x88\x80"), ERR_INPUT, "past the end" },
		{ "runs adding past width", B("#?RADIANCE\n\n-Y 1 +X 8\n"
			"\x02\x02\x00\x08\x85\x80\x84\x80"), ERR_INPUT, "past the end" },
		{ "literal past width", B("#?RADIANCE\n\n-Y 1 +X 8\n"
			"\x02\x02\x00\x08\x09\x01\x02\x03\x04\x05\x06\x07\x08\x09"),
			ERR_INPUT, "past the end" },
		{ "scanline length mismatch", B("#?RADIANCE\n\n-Y 1 +X 8\n"
			"\x02\x02\x00\x09\x89\x80\x89\x80\x89\x80\x89\x80"), ERR_INPUT,
			"length" },
		{ "old run past width", B("#?RADIANCE\n\n-Y 1 +X 3\n"
			"\x80\x80\x80\x81\x01\x01\x01\x05"), ERR_INPUT, "past the end" },
		{ "old run count overflow", B("#?RADIANCE\n\n-Y 1 +X 3\n"
			"\x80\x80\x80\x81\x01\x01\x01\x00\x01\x01\x01\x00"
			"\x01\x01\x01\x00\x01\x01\x01\x01"), ERR_INPUT, "past the end" },
		{ "old run with nothing before", B("#?RADIANCE\n\n-Y 1 +X 3\n"
			"\x01\x01\x01\x02"), ERR_INPUT, "no pixel before" },
	};
	const char *path = path_in(state, "bad.hdr");
	size_t i;

	for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
		img_read_info info;
		img_image im;
		err_rec e;
		int rc;

		spit(path, cases[i].bytes, cases[i].len);
		err_clear(&e);
		rc = img_read_hdr(path, &im, &info, &e);
		if (rc != cases[i].code || strstr(e.msg, cases[i].msg) == NULL)
			fail_msg("%s: got %d '%s', want %d '%s'", cases[i].what, rc,
				e.msg, cases[i].code, cases[i].msg);
		assert_null(im.rgb);
		assert_int_equal(im.width, 0);
		assert_null(info.text);
		assert_string_equal(e.file, path);
	}
}

static void
test_hdr_garbage(void **state)
{
	static const char valid_head[] = "#?RADIANCE\n\n-Y 4000 +X 4000\n";
	const size_t n = 10u << 20;
	const char *path = path_in(state, "garbage.hdr");
	unsigned char *buf = malloc(n);
	img_image im;
	err_rec e;
	size_t i;

	assert_non_null(buf);
	for (i = 0; i < n; i++)
		buf[i] = (unsigned char)(rng_uniform() * 256);
	buf[0] = 'x';                 /* pure garbage: no magic */
	spit(path, buf, n);
	assert_int_equal(img_read(path, &im, NULL, &e), ERR_INPUT);
	assert_int_equal(img_read_hdr(path, &im, NULL, &e), ERR_INPUT);
	assert_null(im.rgb);

	/* A magic line, then 10 MB with no line end: one endless header. */
	for (i = 0; i < n; i++)
		if (buf[i] == '\n' || buf[i] == '\0')
			buf[i] = 'a';
	buf[0] = '#';
	buf[1] = '?';
	spit(path, buf, n);
	assert_int_equal(img_read_hdr(path, &im, NULL, &e), ERR_INPUT);
	assert_null(im.rgb);

	/* A valid header, then 10 MB of noise for a 64 MB picture. */
	memcpy(buf, valid_head, sizeof valid_head - 1);
	spit(path, buf, n);
	assert_int_equal(img_read_hdr(path, &im, NULL, &e), ERR_INPUT);
	assert_null(im.rgb);
	free(buf);
}

/* ---- writing: options, atomicity -------------------------------------- */

static void
test_write_bad_header_lines(void **state)
{
	static const char *const bad[][1] = {
		{ "two\nlines" }, { "" }, { "FORMAT=32-bit_rle_xyze" }, { "cr\r" },
	};
	const char *path = path_in(state, "lines.hdr");
	fixture *fx = *state;
	int before = count_entries(fx->dir);
	img_write_opts o;
	img_image im;
	size_t i;

	assert_int_equal(img_alloc(&im, 2, 2, NULL), ERR_OK);
	for (i = 0; i < sizeof bad / sizeof bad[0]; i++) {
		err_rec e;

		img_write_opts_init(&o);
		o.header_lines = bad[i];
		o.n_header_lines = 1;
		assert_int_equal(img_write(path, &im, &o, &e), ERR_INPUT);
	}
	img_write_opts_init(&o);
	o.exposure = 0;
	assert_int_equal(img_write(path, &im, &o, NULL), ERR_INPUT);
	assert_int_equal(count_entries(fx->dir), before);
	img_free(&im);
}

static void
test_write_missing_folder(void **state)
{
	static const char *const names[] = {
		"missing/out.hdr", "missing/out.exr", "missing/out.png",
	};
	fixture *fx = *state;
	int before = count_entries(fx->dir);
	img_image im;
	size_t i;

	assert_int_equal(img_alloc(&im, 4, 4, NULL), ERR_OK);
	for (i = 0; i < 3; i++) {
		const char *path = path_in(state, names[i]);
		struct stat st;
		err_rec e;

		err_clear(&e);
		assert_int_equal(img_write(path, &im, NULL, &e), ERR_SYSTEM);
		assert_non_null(strstr(e.msg, path));
		assert_int_equal(stat(path_in(state, "missing"), &st), -1);
	}
	assert_int_equal(count_entries(fx->dir), before);
	img_free(&im);
}

static void
test_failed_write_keeps_destination(void **state)
{
	static const char *const names[] = { "keep.hdr", "keep.exr", "keep.png" };
	fixture *fx = *state;
	img_image good, bad;
	size_t i;

	assert_int_equal(img_alloc(&good, 9, 5, NULL), ERR_OK);
	fill_random(&good);
	assert_int_equal(img_alloc(&bad, 9, 5, NULL), ERR_OK);
	fill_random(&bad);
	for (i = 0; i < 3; i++) {
		char path[512];
		unsigned char *before, *after;
		size_t len0, len1;
		int entries;
		err_rec e;

		snprintf(path, sizeof path, "%s", path_in(state, names[i]));
		assert_int_equal(img_write(path, &good, NULL, &e), ERR_OK);
		before = slurp(path, &len0);
		entries = count_entries(fx->dir);

		set_px(&bad, 8, 4, 1, NAN, 1);
		err_clear(&e);
		assert_int_equal(img_write(path, &bad, NULL, &e), ERR_INPUT);
		assert_non_null(strstr(e.msg, "(8, 4)"));
		set_px(&bad, 8, 4, 1, 1, INFINITY);
		assert_int_equal(img_write(path, &bad, NULL, &e), ERR_INPUT);
		set_px(&bad, 8, 4, 1, 1, 1);

		after = slurp(path, &len1);
		assert_int_equal(len0, len1);
		assert_memory_equal(before, after, len0);
		assert_int_equal(count_entries(fx->dir), entries);
		free(before);
		free(after);
	}

	/* A failure found mid-stream, after the temporary holds a header. */
	{
		char path[512];
		unsigned char *before, *after;
		size_t len0, len1;
		int entries;
		err_rec e;

		snprintf(path, sizeof path, "%s", path_in(state, "keep.hdr"));
		before = slurp(path, &len0);
		entries = count_entries(fx->dir);
		set_px(&bad, 8, 4, 3e38f, 0, 0);
		assert_int_equal(img_write(path, &bad, NULL, &e), ERR_INPUT);
		assert_non_null(strstr(e.msg, "too bright"));
		after = slurp(path, &len1);
		assert_int_equal(len0, len1);
		assert_memory_equal(before, after, len0);
		assert_int_equal(count_entries(fx->dir), entries);
		free(before);
		free(after);
	}
	img_free(&good);
	img_free(&bad);
}

static void
test_write_format_choice(void **state)
{
	img_write_opts o;
	img_read_info info;
	img_image im, back;
	err_rec e;

	assert_int_equal(img_alloc(&im, 3, 3, NULL), ERR_OK);
	err_clear(&e);
	assert_int_equal(img_write(path_in(state, "x.tif"), &im, NULL, &e),
		ERR_INPUT);
	assert_non_null(strstr(e.msg, "x.tif"));
	assert_int_equal(img_write(path_in(state, "noext"), &im, NULL, &e),
		ERR_INPUT);
	assert_int_equal(img_write(path_in(state, "UPPER.HDR"), &im, NULL, &e),
		ERR_OK);
	assert_int_equal(img_read(path_in(state, "UPPER.HDR"), &back, &info, &e),
		ERR_OK);
	assert_int_equal(info.format, IMG_FORMAT_HDR);
	img_read_info_free(&info);
	img_free(&back);
	assert_int_equal(img_write(path_in(state, "x.pic"), &im, NULL, &e),
		ERR_OK);

	/* The option wins over the suffix; reading goes by content. */
	img_write_opts_init(&o);
	o.format = IMG_FORMAT_PNG;
	assert_int_equal(img_write(path_in(state, "really.dat"), &im, &o, &e),
		ERR_OK);
	assert_int_equal(img_read(path_in(state, "really.dat"), &back, &info,
		&e), ERR_OK);
	assert_int_equal(info.format, IMG_FORMAT_PNG);
	img_read_info_free(&info);
	img_free(&back);
	o.format = IMG_FORMAT_EXR;
	assert_int_equal(img_write(path_in(state, "really.dat"), &im, &o, &e),
		ERR_OK);
	assert_int_equal(img_read(path_in(state, "really.dat"), &back, &info,
		&e), ERR_OK);
	assert_int_equal(info.format, IMG_FORMAT_EXR);
	img_read_info_free(&info);
	img_free(&back);

	spit(path_in(state, "junk.bin"), "hello", 5);
	assert_int_equal(img_read(path_in(state, "junk.bin"), &back, NULL, &e),
		ERR_INPUT);
	assert_int_equal(img_read(path_in(state, "nonexistent"), &back, NULL,
		&e), ERR_SYSTEM);
	img_free(&im);
}

/* ---- OpenEXR ----------------------------------------------------------- */

/* What the OpenEXR library itself says about a file. */
static void
check_exr_file(const char *path, exr_pixel_type_t want_type, int w, int h)
{
	exr_context_t ctx = NULL;
	exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
	const exr_attr_chlist_t *chl;
	exr_attr_chromaticities_t chr;
	exr_attr_box2i_t dw;
	int i;

	init.flags = EXR_CONTEXT_FLAG_SILENT_HEADER_PARSE;
	assert_int_equal(exr_start_read(&ctx, path, &init), EXR_ERR_SUCCESS);
	assert_int_equal(exr_get_channels(ctx, 0, &chl), EXR_ERR_SUCCESS);
	assert_int_equal(chl->num_channels, 3);
	for (i = 0; i < 3; i++)
		assert_int_equal(chl->entries[i].pixel_type, want_type);
	assert_int_equal(exr_get_data_window(ctx, 0, &dw), EXR_ERR_SUCCESS);
	assert_int_equal(dw.max.x - dw.min.x + 1, w);
	assert_int_equal(dw.max.y - dw.min.y + 1, h);
	assert_int_equal(exr_attr_get_chromaticities(ctx, 0, "chromaticities",
		&chr), EXR_ERR_SUCCESS);
	assert_close((double)chr.red_x, 0.64, 1e-6, 0);
	assert_close((double)chr.green_y, 0.60, 1e-6, 0);
	assert_close((double)chr.blue_x, 0.15, 1e-6, 0);
	assert_close((double)chr.white_x, 0.3127, 1e-6, 0);
	assert_int_equal(exr_finish(&ctx), EXR_ERR_SUCCESS);
}

static void
exr_round_trip(void **state, enum img_exr_pixel type,
	enum img_exr_compression comp, int w, int h)
{
	const char *path = path_in(state, "rt.exr");
	img_write_opts o;
	img_read_info info;
	img_image im, back;
	size_t i, n = 3 * (size_t)w * (size_t)h;
	err_rec e;

	assert_int_equal(img_alloc(&im, w, h, NULL), ERR_OK);
	for (i = 0; i < n; i++)       /* 1e-3 .. 1e3, a tenth negative */
		im.rgb[i] = (float)(exp(13.8 * (rng_uniform() - 0.5))
			* (rng_uniform() < 0.1 ? -1 : 1));
	test_opts(&o);
	o.exr_pixel = type;
	o.exr_compression = comp;
	assert_int_equal(img_write(path, &im, &o, &e), ERR_OK);
	check_exr_file(path, type == IMG_EXR_HALF ? EXR_PIXEL_HALF
		: EXR_PIXEL_FLOAT, w, h);
	assert_int_equal(img_read(path, &back, &info, &e), ERR_OK);
	assert_int_equal(info.format, IMG_FORMAT_EXR);
	assert_non_null(strstr(info.text, header_lines[1]));
	assert_non_null(strstr(info.text, "SOFTWARE=gonio-test"));
	assert_int_equal(back.width, w);
	assert_int_equal(back.height, h);
	for (i = 0; i < n; i++) {
		if (type == IMG_EXR_FLOAT)
			assert_true(back.rgb[i] == im.rgb[i]);
		else          /* half: 11 significant bits, 2^-11 relative */
			assert_close((double)back.rgb[i], (double)im.rgb[i], 0, 0x1p-11);
	}
	img_read_info_free(&info);
	img_free(&back);
	img_free(&im);
}

static void
test_exr_round_trip(void **state)
{
	exr_round_trip(state, IMG_EXR_HALF, IMG_EXR_ZIP, 33, 37);
	exr_round_trip(state, IMG_EXR_FLOAT, IMG_EXR_ZIP, 33, 37);
	exr_round_trip(state, IMG_EXR_HALF, IMG_EXR_PIZ, 50, 70);
	exr_round_trip(state, IMG_EXR_FLOAT, IMG_EXR_PIZ, 50, 70);
	exr_round_trip(state, IMG_EXR_HALF, IMG_EXR_NONE, 5, 3);
	exr_round_trip(state, IMG_EXR_FLOAT, IMG_EXR_NONE, 1, 1);
}

static void
test_exr_half_saturates(void **state)
{
	const char *path = path_in(state, "bright.exr");
	img_image im, back;
	err_rec e;

	assert_int_equal(img_alloc(&im, 2, 1, NULL), ERR_OK);
	set_px(&im, 0, 0, 1e6f, -1e6f, 65504);
	set_px(&im, 1, 0, 1, 0.5f, 0.25f);     /* exact in half */
	assert_int_equal(img_write(path, &im, NULL, &e), ERR_OK);
	assert_int_equal(img_read(path, &back, NULL, &e), ERR_OK);
	assert_close((double)back.rgb[0], 65504, 0, 0);
	assert_close((double)back.rgb[1], -65504, 0, 0);
	assert_close((double)back.rgb[2], 65504, 0, 0);
	assert_close((double)back.rgb[3], 1, 0, 0);
	assert_close((double)back.rgb[4], 0.5, 0, 0);
	assert_close((double)back.rgb[5], 0.25, 0, 0);
	img_free(&back);
	img_free(&im);
}

static void
test_exr_malformed(void **state)
{
	const char *good = path_in(state, "good.exr");
	char badpath[512];
	unsigned char *bytes;
	img_image im;
	size_t len, cut;
	err_rec e;

	snprintf(badpath, sizeof badpath, "%s", path_in(state, "bad.exr"));
	assert_int_equal(img_alloc(&im, 40, 40, NULL), ERR_OK);
	fill_random(&im);
	assert_int_equal(img_write(good, &im, NULL, &e), ERR_OK);
	img_free(&im);
	bytes = slurp(good, &len);
	for (cut = 0; cut < len; cut += len / 7 + 1) {
		spit(badpath, bytes, cut);
		err_clear(&e);
		assert_true(img_read_exr(badpath, &im, NULL, &e) < 0);
		assert_null(im.rgb);
		assert_true(e.msg[0] != '\0');
	}
	/* Magic, then noise. */
	for (cut = 4; cut < len; cut++)
		bytes[cut] = (unsigned char)(rng_uniform() * 256);
	spit(badpath, bytes, len);
	assert_true(img_read(badpath, &im, NULL, &e) < 0);
	assert_null(im.rgb);
	free(bytes);
}

/* ---- PNG --------------------------------------------------------------- */

static void
test_png_srgb_values(void **state)
{
	/* Bytes worked from the sRGB definition, round(255 V). */
	static const struct { float linear; unsigned char byte; } cases[] = {
		{ 0, 0 }, { 0.0031308f, 10 }, { 0.5f, 188 }, { 1, 255 }, { 2, 255 },
		{ -1, 0 }, { 0.001f, 3 }, { 0.2f, 124 }, { 0.04f, 56 },
		{ 0.9f, 243 }, { 0.0001f, 0 },
	};
	const int n = (int)(sizeof cases / sizeof cases[0]);
	const char *path = path_in(state, "values.png");
	img_write_opts o;
	img_read_info info;
	img_image im, back;
	unsigned char *bytes;
	int w, h, x;
	err_rec e;

	assert_int_equal(img_alloc(&im, n, 2, NULL), ERR_OK);
	for (x = 0; x < n; x++) {
		float v = cases[x].linear;
		set_px(&im, x, 0, v, v, v);
		set_px(&im, x, 1, v / 4, 0, 100);     /* exposure 4 below */
	}
	test_opts(&o);
	o.exposure = 4;
	assert_int_equal(img_write(path, &im, &o, &e), ERR_OK);
	assert_int_equal(img_read_png8(path, &w, &h, &bytes, &e), ERR_OK);
	assert_int_equal(w, n);
	assert_int_equal(h, 2);
	for (x = 0; x < n; x++) {
		/* Row 1 holds the table's values divided by the exposure. */
		assert_int_equal(bytes[3 * (n + x)], cases[x].byte);
		assert_int_equal(bytes[3 * (n + x) + 1], 0);
		assert_int_equal(bytes[3 * (n + x) + 2], 255);
	}
	/* Row 0, pixel 1: 4 * 0.0031308 = 0.0125232, sRGB 0.115072 * 255. */
	assert_int_equal(bytes[3 * 1], 29);
	free(bytes);

	/* Exposure 1: row 0 is the table itself. */
	o.exposure = 1;
	assert_int_equal(img_write(path, &im, &o, &e), ERR_OK);
	assert_int_equal(img_read_png8(path, &w, &h, &bytes, &e), ERR_OK);
	for (x = 0; x < n; x++) {
		assert_int_equal(bytes[3 * x], cases[x].byte);
		assert_int_equal(bytes[3 * x + 2], cases[x].byte);
	}
	free(bytes);

	/* Linear read-back inverts the curve to within half a step. */
	assert_int_equal(img_read(path, &back, &info, &e), ERR_OK);
	assert_int_equal(info.format, IMG_FORMAT_PNG);
	assert_non_null(strstr(info.text, header_lines[0]));
	assert_non_null(strstr(info.text, "SOFTWARE=gonio-test"));
	assert_close((double)px_at(&back, 2, 0)[0], 0.5, 0.003, 0);
	assert_close((double)px_at(&back, 0, 0)[0], 0, 0, 0);
	assert_close((double)px_at(&back, 3, 0)[0], 1, 0, 0);
	img_read_info_free(&info);
	img_free(&back);
	img_free(&im);
}

static void
test_png_chunks(void **state)
{
	const char *path = path_in(state, "chunks.png");
	png_structp png;
	png_infop info;
	img_image im;
	int intent = -1;
	err_rec e;
	FILE *fp;

	assert_int_equal(img_alloc(&im, 2, 2, NULL), ERR_OK);
	assert_int_equal(img_write(path, &im, NULL, &e), ERR_OK);
	img_free(&im);
	fp = fopen(path, "rb");
	assert_non_null(fp);
	png = png_create_read_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
	assert_non_null(png);
	info = png_create_info_struct(png);
	assert_non_null(info);
	if (setjmp(png_jmpbuf(png)))
		fail_msg("libpng could not read our PNG");
	png_init_io(png, fp);
	png_read_info(png, info);
	assert_true(png_get_valid(png, info, PNG_INFO_sRGB) != 0);
	assert_true(png_get_sRGB(png, info, &intent) != 0);
	assert_int_equal(intent, PNG_sRGB_INTENT_PERCEPTUAL);
	assert_int_equal(png_get_bit_depth(png, info), 8);
	assert_int_equal(png_get_color_type(png, info), PNG_COLOR_TYPE_RGB);
	png_destroy_read_struct(&png, &info, NULL);
	fclose(fp);
}

static void
test_png_malformed(void **state)
{
	const char *good = path_in(state, "goodpng.png");
	char badpath[512];
	unsigned char *bytes;
	img_image im;
	size_t len, cut;
	err_rec e;

	snprintf(badpath, sizeof badpath, "%s", path_in(state, "bad.png"));
	assert_int_equal(img_alloc(&im, 30, 30, NULL), ERR_OK);
	fill_random(&im);
	assert_int_equal(img_write(good, &im, NULL, &e), ERR_OK);
	img_free(&im);
	bytes = slurp(good, &len);
	for (cut = 0; cut < len; cut += len / 9 + 1) {
		spit(badpath, bytes, cut);
		err_clear(&e);
		assert_true(img_read_png(badpath, &im, NULL, &e) < 0);
		assert_null(im.rgb);
		assert_true(e.msg[0] != '\0');
	}
	bytes[len / 2] ^= 0x55;       /* CRC or zlib error */
	spit(badpath, bytes, len);
	assert_int_equal(img_read_png(badpath, &im, NULL, &e), ERR_INPUT);
	assert_null(im.rgb);
	free(bytes);
}

/* The PNG CRC (ISO 3309 polynomial, bit by bit), to build test files. */
static unsigned long
crc_png(const unsigned char *p, size_t n)
{
	unsigned long c = 0xffffffffUL;
	size_t i;
	int k;

	for (i = 0; i < n; i++) {
		c ^= p[i];
		for (k = 0; k < 8; k++)
			c = c & 1 ? 0xedb88320UL ^ (c >> 1) : c >> 1;
	}
	return c ^ 0xffffffffUL;
}

static size_t
put_be32(unsigned char *p, unsigned long v)
{
	p[0] = (unsigned char)(v >> 24);
	p[1] = (unsigned char)(v >> 16);
	p[2] = (unsigned char)(v >> 8);
	p[3] = (unsigned char)v;
	return 4;
}

/* Signature and IHDR of a w x h 8-bit RGB PNG into p; its length (33). */
static size_t
png_head(unsigned char *p, unsigned long w, unsigned long h)
{
	static const unsigned char sig[8] = { 0x89, 'P', 'N', 'G', '\r', '\n',
		0x1a, '\n' };
	size_t n = 8;

	memcpy(p, sig, 8);
	n += put_be32(p + n, 13);
	memcpy(p + n, "IHDR", 4);
	n += 4;
	n += put_be32(p + n, w);
	n += put_be32(p + n, h);
	memcpy(p + n, "\x08\x02\x00\x00\x00", 5);
	n += 5;
	n += put_be32(p + n, crc_png(p + 12, 17));
	return n;
}

/*
 * Memory follows the file, not the header: a 44-byte file declaring a
 * 0x7fff0000-byte tEXt chunk is refused before anything is allocated (and
 * fast), and an IHDR of 8192 x 8192 in a file far too short for its
 * compressed rows is refused by its size.
 */
static void
test_png_limits(void **state)
{
	const char *path = path_in(state, "big.png");
	unsigned char buf[64];
	struct timespec t0, t1;
	img_image im;
	err_rec e;
	size_t n;
	double secs;

	n = png_head(buf, 1, 1);
	n += put_be32(buf + n, 0x7fff0000UL);
	memcpy(buf + n, "tEXtabc", 7);
	n += 7;
	assert_int_equal(n, 44);
	spit(path, buf, n);
	clock_gettime(CLOCK_MONOTONIC, &t0);
	assert_int_equal(img_read_png(path, &im, NULL, &e), ERR_INPUT);
	clock_gettime(CLOCK_MONOTONIC, &t1);
	secs = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec -
		t0.tv_nsec);
	assert_true(secs < 0.5);
	assert_null(im.rgb);
	assert_string_equal(e.file, path);
	assert_non_null(strstr(e.msg, "tEXt chunk of 2147418112 bytes is longer "
		"than the rest of the file (3 bytes)"));

	/* 8192 rows of 1 + 3 * 8192 bytes: deflate needs 195,000 bytes at
	 * least; an empty IDAT and IEND make 57 */
	n = png_head(buf, 8192, 8192);
	n += put_be32(buf + n, 0);
	memcpy(buf + n, "IDAT", 4);
	n += 4;
	n += put_be32(buf + n, crc_png((const unsigned char *)"IDAT", 4));
	n += put_be32(buf + n, 0);
	memcpy(buf + n, "IEND", 4);
	n += 4;
	n += put_be32(buf + n, crc_png((const unsigned char *)"IEND", 4));
	spit(path, buf, n);
	assert_int_equal(img_read_png(path, &im, NULL, &e), ERR_INPUT);
	assert_null(im.rgb);
	assert_non_null(strstr(e.msg, "picture size 8192 x 8192 needs at least "
		"195092 bytes of data, the file has 57"));
}

/* ---- values and comparison --------------------------------------------- */

static void
test_srgb_curve(void **state)
{
	double x;

	(void)state;
	assert_close(img_srgb_encode(0.5), 0.7353569830524495, 1e-15, 0);
	/* The two pieces meet at the threshold (to 1e-8: the published
	 * constants are rounded). */
	assert_close(12.92 * 0.0031308, 1.055 * pow(0.0031308, 1 / 2.4) - 0.055,
		1e-7, 0);
	assert_close(img_srgb_encode(0.0031308), 0.040449936, 1e-12, 0);
	assert_close(img_srgb_encode(0.001), 0.01292, 1e-15, 0);
	assert_close(img_srgb_encode(-3), 0, 0, 0);
	assert_close(img_srgb_encode(7), 1, 0, 0);
	assert_close(img_srgb_encode((double)NAN), 0, 0, 0);
	for (x = 0; x <= 1; x += 1.0 / 64)
		assert_close(img_srgb_decode(img_srgb_encode(x)), x, 1e-12, 1e-12);
}

static void
test_luminance(void **state)
{
	(void)state;
	assert_close(img_luminance(1, 1, 1, IMG_LUM_RADIANCE), 1, 1e-15, 0);
	assert_close(img_luminance(1, 1, 1, IMG_LUM_REC709), 1, 1e-15, 0);
	assert_close(img_luminance(1, 0, 0, IMG_LUM_RADIANCE), 0.265, 0, 0);
	assert_close(img_luminance(0, 1, 0, IMG_LUM_RADIANCE), 0.670, 0, 0);
	assert_close(img_luminance(0, 0, 1, IMG_LUM_RADIANCE), 0.065, 0, 0);
	assert_close(img_luminance(1, 0, 0, IMG_LUM_REC709), 0.2126, 0, 0);
	assert_close(img_luminance(0, 1, 0, IMG_LUM_REC709), 0.7152, 0, 0);
	assert_close(img_luminance(0, 0, 1, IMG_LUM_REC709), 0.0722, 0, 0);
}

static void
test_compare(void **state)
{
	img_image a, b, c;
	img_diff d;
	err_rec e;
	size_t i;

	(void)state;
	assert_int_equal(img_alloc(&a, 4, 5, NULL), ERR_OK);
	assert_int_equal(img_alloc(&b, 4, 5, NULL), ERR_OK);
	for (i = 0; i < 60; i++)
		a.rgb[i] = b.rgb[i] = 0.5f;
	a.rgb[3 * (2 * 4 + 3) + 1] = 0.5f + 0.25f;    /* pixel (3, 2), green */
	a.rgb[3 * (4 * 4 + 0) + 2] = 0.5f - 0.125f;   /* pixel (0, 4), blue */
	assert_int_equal(img_compare(&a, &b, IMG_LUM_RADIANCE, &d, &e), ERR_OK);
	assert_close(d.max_abs, 0.25, 0, 0);
	assert_int_equal(d.max_x, 3);
	assert_int_equal(d.max_y, 2);
	assert_close(d.rmse, sqrt((0.25 * 0.25 + 0.125 * 0.125) / 60), 1e-15, 0);
	assert_close(d.mean_lum, 0.5, 1e-15, 0);
	assert_close(d.rel_rmse, d.rmse / 0.5, 1e-15, 0);
	assert_close(d.rel_max, 0.5, 1e-15, 0);

	/* Rec. 709 weights on a coloured reference: mean of 0.2126 r. */
	for (i = 0; i < 20; i++) {
		b.rgb[3 * i] = 2;
		b.rgb[3 * i + 1] = b.rgb[3 * i + 2] = 0;
	}
	assert_int_equal(img_compare(&a, &b, IMG_LUM_REC709, &d, &e), ERR_OK);
	assert_close(d.mean_lum, 0.4252, 1e-12, 0);

	/* Against black: equal gives 0, different gives infinity. */
	memset(a.rgb, 0, 60 * sizeof(float));
	memset(b.rgb, 0, 60 * sizeof(float));
	assert_int_equal(img_compare(&a, &b, IMG_LUM_RADIANCE, &d, &e), ERR_OK);
	assert_close(d.rel_rmse, 0, 0, 0);
	a.rgb[7] = 1;
	assert_int_equal(img_compare(&a, &b, IMG_LUM_RADIANCE, &d, &e), ERR_OK);
	assert_true(isinf(d.rel_rmse) && isinf(d.rel_max));

	assert_int_equal(img_alloc(&c, 5, 4, NULL), ERR_OK);
	assert_int_equal(img_compare(&a, &c, IMG_LUM_RADIANCE, &d, &e),
		ERR_INPUT);
	img_free(&a);
	img_free(&b);
	img_free(&c);
}

static void
test_alloc_limits(void **state)
{
	static const struct { int w, h, code; } cases[] = {
		{ 3, 2, ERR_OK }, { 0, 5, ERR_INPUT }, { 5, -1, ERR_INPUT },
		{ IMG_MAX_DIM + 1, 1, ERR_LIMIT }, { 1, IMG_MAX_DIM + 1, ERR_LIMIT },
		{ IMG_MAX_DIM, IMG_MAX_DIM, ERR_LIMIT }, { INT_MAX, INT_MAX, ERR_LIMIT },
		{ IMG_MAX_DIM, 1, ERR_OK },
	};
	size_t i;

	(void)state;
	for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
		img_image im;
		err_rec e;

		assert_int_equal(img_alloc(&im, cases[i].w, cases[i].h, &e),
			cases[i].code);
		if (cases[i].code == ERR_OK) {
			size_t k, n = 3 * (size_t)cases[i].w * (size_t)cases[i].h;
			assert_int_equal(im.width, cases[i].w);
			for (k = 0; k < n; k++)
				assert_true(im.rgb[k] == 0);
		} else {
			assert_null(im.rgb);
		}
		img_free(&im);
		img_free(&im);          /* twice is harmless */
	}
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_rgbe_encode_table),
		cmocka_unit_test(test_rgbe_encode_refuses),
		cmocka_unit_test(test_rgbe_decode_table),
		cmocka_unit_test(test_hdr_tiny_rle_bytes),
		cmocka_unit_test(test_hdr_flat_small_bytes),
		cmocka_unit_test(test_hdr_rle_flat_colour_small),
		cmocka_unit_test(test_hdr_round_trip_random),
		cmocka_unit_test(test_hdr_exposure),
		cmocka_unit_test(test_primaries_exr_exposure),
		cmocka_unit_test(test_hdr_read_handmade_flat),
		cmocka_unit_test(test_hdr_read_handmade_rle),
		cmocka_unit_test(test_hdr_read_stream_memory),
		cmocka_unit_test(test_hdr_write_stream_error),
		cmocka_unit_test(test_hdr_malformed_table),
		cmocka_unit_test(test_hdr_garbage),
		cmocka_unit_test(test_write_bad_header_lines),
		cmocka_unit_test(test_write_missing_folder),
		cmocka_unit_test(test_failed_write_keeps_destination),
		cmocka_unit_test(test_write_format_choice),
		cmocka_unit_test(test_exr_round_trip),
		cmocka_unit_test(test_exr_half_saturates),
		cmocka_unit_test(test_exr_malformed),
		cmocka_unit_test(test_png_srgb_values),
		cmocka_unit_test(test_png_chunks),
		cmocka_unit_test(test_png_malformed),
		cmocka_unit_test(test_png_limits),
		cmocka_unit_test(test_srgb_curve),
		cmocka_unit_test(test_luminance),
		cmocka_unit_test(test_compare),
		cmocka_unit_test(test_alloc_limits),
	};
	return cmocka_run_group_tests(tests, group_setup, group_teardown);
}
