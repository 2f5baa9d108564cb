/*
 * fuzz_flop.c -- the multi-angle colour reader (flop_read), with and
 * without skipping out-of-plane geometries.
 *
 * A failed read leaves the set as it was; a good one gives samples with
 * at most FLOP_MAX_ANGLES finite readings sorted by aspecular angle.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "colour/flop.h"
#include "fuzz.h"

static void check_set(const flop_set *set)
{
	for (int i = 0; i < set->n; i++) {
		const flop_sample *s = &set->s[i];
		if (s->n < 1 || s->n > FLOP_MAX_ANGLES ||
		    !isfinite(s->illumination))
			abort();
		for (int j = 0; j < s->n; j++) {
			const flop_reading *r = &s->r[j];
			if (!isfinite(r->aspecular) || !isfinite(r->lab[0]) ||
			    !isfinite(r->lab[1]) || !isfinite(r->lab[2]))
				abort();
			if (j > 0 && !(s->r[j - 1].aspecular < r->aspecular))
				abort();
		}
	}
}

static void read_once(const uint8_t *data, size_t size, int flags,
	flop_set *set)
{
	/* fmemopen refuses an empty buffer: an empty input is /dev/null */
	FILE *fp = size ? fmemopen((void *)data, size, "r")
		: fopen("/dev/null", "r");
	if (!fp)
		return;
	err_rec e;
	err_clear(&e);
	int before = set->n;
	int rc = flop_read(fp, "fuzz.csv", flags, set, &e);
	fclose(fp);
	fuzz_check(rc, &e, "flop_read");
	if (rc != ERR_OK && set->n != before)
		abort();
	check_set(set);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	flop_set set;
	flop_set_init(&set);
	read_once(data, size, 0, &set);
	read_once(data, size, FLOP_READ_SKIP_OUT_OF_PLANE, &set);
	flop_set_free(&set);
	return 0;
}
