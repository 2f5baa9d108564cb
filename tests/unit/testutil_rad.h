/*
 * testutil_rad.h -- read back the Radiance primitives the writers emit, so
 * tests can check them token by token (comments skipped).
 */
#ifndef GONIO_TESTUTIL_RAD_H
#define GONIO_TESTUTIL_RAD_H

#define TRAD_MAX 256

typedef struct trad_prim {
	char modifier[64], type[64], id[64];
	int nstr;
	char str[TRAD_MAX][128];
	int nint;
	int nreal;
	double real[TRAD_MAX];
} trad_prim;

/*
 * Parse the primitives of text into out[0..max-1]; returns their number,
 * or -1 when the text is not well formed (counts that do not match, a
 * real that is not a number).
 */
int trad_parse(const char *text, trad_prim *out, int max);

#endif
