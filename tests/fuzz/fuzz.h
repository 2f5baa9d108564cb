/*
 * fuzz.h -- what every harness in tests/fuzz shares.
 *
 * A harness defines LLVMFuzzerTestOneInput.  Built with clang and
 * -fsanitize=fuzzer it is a libFuzzer target (make fuzz); linked with
 * replay.c and the project's compiler it replays corpus and crash files
 * (make check).  Besides memory errors, a harness aborts when a call breaks
 * the library's contract: a failure must return a known negative status,
 * the same one in its err_rec, with a message.
 */
#ifndef GONIO_FUZZ_H
#define GONIO_FUZZ_H

#include <stddef.h>
#include <stdint.h>

#include "base/err.h"
#include "image/img.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* Abort unless rc is ERR_OK, or a known status explained in e. */
void fuzz_check(int rc, const err_rec *e, const char *what);

/* A NUL-terminated copy of the input (malloc'd; NULL when out of memory). */
char *fuzz_text(const uint8_t *data, size_t size);

/* The input written to this process's scratch file (whose path this
 * returns, or NULL when it cannot be written), for readers that open a
 * path.  Suffix is part of the name (".png"). */
const char *fuzz_file(const uint8_t *data, size_t size, const char *suffix);

/* What every picture reader promises: on success a picture within the
 * caps (with finite, non-negative pixels when nonneg is set); on failure a
 * known status with a message and no picture.  Frees both afterwards. */
void fuzz_check_image(int rc, const err_rec *e, img_image *im,
	img_read_info *info, int nonneg, const char *what);

/* A reader that opens a path (img_read_exr, img_read_png) on the input. */
typedef int (*fuzz_image_reader)(const char *path, img_image *im,
	img_read_info *info, err_rec *e);
void fuzz_read_image_file(const uint8_t *data, size_t size,
	const char *suffix, fuzz_image_reader read, const char *what);

#endif
