/*
 * fuzz_hdr.c -- the Radiance HDR reader, from a stream.
 *
 * A picture read must have a size within the caps, and finite,
 * non-negative pixels (RGBE cannot encode anything else).
 */
#include <stdio.h>

#include "fuzz.h"
#include "image/img.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	if (size == 0)
		return 0;
	FILE *fp = fmemopen((void *)data, size, "r");
	if (!fp)
		return 0;
	img_image im = { 0, 0, NULL };
	img_read_info info;
	err_rec e;
	err_clear(&e);
	int rc = img_hdr_read_stream(fp, "fuzz.hdr", &im, &info, &e);
	fclose(fp);
	fuzz_check_image(rc, &e, &im, &info, 1, "img_hdr_read_stream");
	return 0;
}
