/*
 * fuzz_exr.c -- the OpenEXR reader, from a file as the tools read it.
 *
 * A picture read must have a size within the caps; a failure leaves no
 * picture.
 */
#include "fuzz.h"
#include "image/img.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	fuzz_read_image_file(data, size, ".exr", img_read_exr, "img_read_exr");
	return 0;
}
