#include "testutil.h"
#include "testutil_paints.h"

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
