/*
 * fuzzutil.c -- the checks and scratch files every harness uses.
 */
#include "fuzz.h"

#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cal/cal.h"

void fuzz_check(int rc, const err_rec *e, const char *what)
{
	if (rc == ERR_OK)
		return;
	int known = rc == ERR_INPUT || rc == ERR_SYSTEM || rc == ERR_NOMEM ||
		rc == ERR_LIMIT || rc == CAL_ERR_COMPUTE;
	if (!known || e->code != rc || e->msg[0] == '\0') {
		fprintf(stderr, "fuzz: %s: status %d, record %d, message '%s'\n",
			what, rc, e->code, e->msg);
		abort();
	}
}

char *fuzz_text(const uint8_t *data, size_t size)
{
	char *t = malloc(size + 1);
	if (t) {
		if (size)
			memcpy(t, data, size);
		t[size] = '\0';
	}
	return t;
}

const char *fuzz_file(const uint8_t *data, size_t size, const char *suffix)
{
	/* One name per process and suffix kind; rewritten for every input. */
	static char path[256];
	const char *dir = getenv("TMPDIR");
	if (!dir || !*dir)
		dir = "/tmp";
	snprintf(path, sizeof path, "%s/gonio-fuzz-%ld%s", dir, (long)getpid(),
		suffix);
	int fd = open(path, O_WRONLY | O_CREAT | O_TRUNC, 0600);
	if (fd < 0)
		return NULL;
	size_t done = 0;
	while (done < size) {
		ssize_t n = write(fd, data + done, size - done);
		if (n <= 0) {
			close(fd);
			unlink(path);
			return NULL;
		}
		done += (size_t)n;
	}
	close(fd);
	return path;
}

void fuzz_check_image(int rc, const err_rec *e, img_image *im,
	img_read_info *info, int nonneg, const char *what)
{
	fuzz_check(rc, e, what);
	if (rc == ERR_OK) {
		if (im->width < 1 || im->height < 1 || !im->rgb ||
		    (long)im->width * im->height > IMG_MAX_PIXELS)
			abort();
		size_t n = 3 * (size_t)im->width * (size_t)im->height;
		for (size_t i = 0; nonneg && i < n; i++)
			if (!isfinite(im->rgb[i]) || im->rgb[i] < 0)
				abort();
		img_read_info_free(info);
	} else if (im->rgb) {
		abort();
	}
	img_free(im);
}

void fuzz_read_image_file(const uint8_t *data, size_t size,
	const char *suffix, fuzz_image_reader read, const char *what)
{
	const char *path = fuzz_file(data, size, suffix);
	if (!path)
		return;
	img_image im = { 0, 0, NULL };
	img_read_info info;
	err_rec e;
	err_clear(&e);
	int rc = read(path, &im, &info, &e);
	fuzz_check_image(rc, &e, &im, &info, 0, what);
}
