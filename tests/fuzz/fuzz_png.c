/*
 * fuzz_png.c -- the PNG reader (libpng), from a file as the tools read it.
 *
 * A picture read must have a size within the caps; a failure leaves no
 * picture.
 */
#include "fuzz.h"
#include "image/img.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	fuzz_read_image_file(data, size, ".png", img_read_png, "img_read_png");
	return 0;
}
