#include "testutil.h"
#include "testutil_paints.h"

#include <string.h>

void
test_read_paints(flop_set *set)
{
	const char *path =
		test_path("tests/data/paints/derived_multiangle_lab.csv");
	FILE *fp = fopen(path, "r");
	err_rec e;

	assert_non_null(fp);
	err_clear(&e);
	flop_set_init(set);
	if (flop_read(fp, path, 0, set, &e) != ERR_OK)
		fail_msg("%s:%ld: %s", e.file, e.line, e.msg);
	fclose(fp);
	assert_int_equal(set->n, 17);
}

const flop_sample *
test_sample_named(const flop_set *set, const char *name)
{
	int i;

	for (i = 0; i < set->n; i++)
		if (strcmp(set->s[i].name, name) == 0)
			return &set->s[i];
	fail_msg("no sample '%s'", name);
	return NULL;
}
