/*
 * img_int.h -- internals shared by the picture writers and readers.
 */
#ifndef GONIO_IMG_INT_H
#define GONIO_IMG_INT_H

#include <stdio.h>

#include "base/afile.h"
#include "image/img.h"


/* Check what every writer needs: a picture, finite pixels, sane options. */
int img_check_write(const char *name, const img_image *im,
	const img_write_opts *opts, err_rec *e);

/* A format's writer into an open atomic file (through its fp or fd). */
typedef int (*img_file_writer)(afile *af, const char *name,
	const img_image *im, const img_write_opts *opts, err_rec *e);

/* What every img_write_<format> does: check im and opts (NULL: the
 * defaults) before anything is created, write through w to a temporary
 * beside path, rename it into place on success, remove it on failure. */
int img_write_file(const char *path, const img_image *im,
	const img_write_opts *opts, img_file_writer w, err_rec *e);
/* The writers themselves, into an open afile. */
int img_hdr_write_af(afile *af, const char *name, const img_image *im,
	const img_write_opts *opts, err_rec *e);
int img_exr_write_af(afile *af, const char *name, const img_image *im,
	const img_write_opts *opts, err_rec *e);
int img_png_write_af(afile *af, const char *name, const img_image *im,
	const img_write_opts *opts, err_rec *e);

/* The primaries and white point of every picture written (sRGB, D65),
 * as Radiance's PRIMARIES= line gives them: red, green, blue, white x y. */
#define IMG_SRGB_PRIMARIES "0.6400 0.3300 0.3000 0.6000 0.1500 0.0600 " \
	"0.3127 0.3290"

/* Header lines plus "SOFTWARE=..." joined by newlines (malloc'd), and
 * "EXPOSURE=..." when the exposure is not 1 (the EXR comments). */
char *img_join_text(const img_write_opts *opts, err_rec *e);
const char *img_software(const img_write_opts *opts);

/* Pixel count or storage size of a w x h picture after checking the caps. */
int img_check_size(long width, long height, const char *name, err_rec *e);

/*
 * Size of the open file fd in bytes, or -1 when it is not a regular file
 * (a pipe): what a reader bounds its memory by.
 */
long img_file_bytes(int fd);

/*
 * Refuse a w x h picture whose data needs at least need bytes of a file of
 * have bytes (have < 0: unknown, nothing refused), so that a short file
 * cannot make a reader allocate what its header declares.
 */
int img_check_room(long width, long height, double need, long have,
	const char *name, err_rec *e);

void img_info_reset(img_read_info *info, enum img_format format);

#endif
