/*
 * meter_instr.c -- the instruments as data.
 *
 * Aperture sizes are Westlund & Meyer's Figure 2 (after Hunter & Harold);
 * the standards' own tolerances allow some latitude, so every value can be
 * overridden from glossmeter's command line.
 */
#include "meter.h"

#include <ctype.h>
#include <string.h>

#include "base/num.h"

#define STD_IOR 1.567   /* polished black glass at 587.6 nm (ISO 2813) */

static const meter_instrument instruments[] = {
	{ "d523-20", "ASTM D523 / ISO 2813", "20 deg specular gloss", "G20",
	  METER_GLOSS, { 20.0, { 0.75, 2.5 }, { 1.80, 3.6 }, STD_IOR, 0, 0 }, 0.0 },
	{ "d523-60", "ASTM D523 / ISO 2813", "60 deg specular gloss", "G60",
	  METER_GLOSS, { 60.0, { 0.75, 2.5 }, { 4.4, 11.7 }, STD_IOR, 0, 0 }, 0.0 },
	{ "d523-85", "ASTM D523 / ISO 2813", "85 deg specular gloss", "G85",
	  METER_GLOSS, { 85.0, { 0.75, 2.5 }, { 4.0, 6.0 }, STD_IOR, 0, 0 }, 0.0 },
	{ "e430-30", "ASTM E430 (30 deg)", "30 deg specular gloss", "G30",
	  METER_GLOSS, { 30.0, { 0.44, 5.0 }, { 0.4, 3.0 }, STD_IOR, 0, 0 }, 0.0 },
	{ "e430-doi", "ASTM E430 (30 deg)", "distinctness of image", "DOI",
	  METER_DOI, { 30.0, { 0.44, 5.0 }, { 0.14, 3.0 }, STD_IOR, 0, 0 }, 0.3 },
	{ "e430-h2", "ASTM E430 (30 deg)", "narrow-angle haze (28/32 deg)", "H2",
	  METER_HAZE, { 30.0, { 0.44, 5.0 }, { 0.4, 3.0 }, STD_IOR, 0, 0 }, 2.0 },
	{ "e430-h5", "ASTM E430 (30 deg)", "wide-angle haze (25/35 deg)", "H5",
	  METER_HAZE, { 30.0, { 0.44, 5.0 }, { 0.4, 3.0 }, STD_IOR, 0, 0 }, 5.0 },
	{ "e430-20", "ASTM E430 (20 deg) / ISO 13803", "haze at 18.1/21.9 deg", "H20",
	  METER_HAZE, { 20.0, { 0.75, 2.5 }, { 1.80, 3.6 }, STD_IOR, 0, 0 }, 1.9 },
	{ "d4039", "ASTM D4039", "haze index G60 - G20", "HI",
	  METER_HAZE_INDEX, { 60.0, { 0.75, 2.5 }, { 4.4, 11.7 }, STD_IOR, 0, 0 }, 0.0 },
};

int
meter_instrument_count(void)
{
	return (int)(sizeof instruments / sizeof instruments[0]);
}

const meter_instrument *
meter_instrument_at(int i)
{
	return i >= 0 && i < meter_instrument_count() ? &instruments[i] : NULL;
}

const meter_instrument *
meter_instrument_find(const char *id)
{
	int i;

	for (i = 0; i < meter_instrument_count(); i++) {
		const char *a = instruments[i].id, *b = id;

		/* ids are ASCII: D523-20 is d523-20 */
		while (*a && tolower((unsigned char)*b) == *a)
			a++, b++;
		if (*a == '\0' && *b == '\0')
			return &instruments[i];
	}
	return NULL;
}

meter_instrument
meter_instrument_custom(double offset)
{
	meter_instrument m = *meter_instrument_find("d523-60");

	m.id = "custom";
	m.standard = "custom geometry";
	m.title = "custom reading";
	m.column = "C";
	m.kind = offset != 0.0 ? METER_HAZE : METER_GLOSS;
	m.offset = fabs(offset);
	return m;
}

int
meter_geom_check(const meter_geom *g, double offset, err_rec *e)
{
	double src_edge, rec_lo, rec_hi;

	int k;

	if (!(g->theta > 0.0 && g->theta < 90.0))
		return err_set(e, ERR_INPUT, "specular angle %g is not in (0, 90) "
			"degrees", g->theta);
	for (k = 0; k < 2; k++) {
		if (!(g->src[k] > 0.0 && g->src[k] < 90.0))
			return err_set(e, ERR_INPUT, "source aperture %g is not in "
				"(0, 90) degrees", g->src[k]);
		if (!(g->rec[k] > 0.0 && g->rec[k] < 90.0))
			return err_set(e, ERR_INPUT, "receptor aperture %g is not in "
				"(0, 90) degrees", g->rec[k]);
	}
	if (!(g->std_ior > 1.0 && g->std_ior <= 4.0))
		return err_set(e, ERR_INPUT, "index of the standard %g is not in "
			"(1, 4]", g->std_ior);
	if (!(fabs(g->tilt) < 45.0))
		return err_set(e, ERR_INPUT, "sample tilt %g is not in (-45, 45) "
			"degrees", g->tilt);
	if (!isfinite(g->rotation))
		return err_set(e, ERR_INPUT, "sample rotation is not finite");
	/* The source must lie above the horizon as a whole: otherwise the
	 * standard itself is lit only in part and the reading means nothing.
	 * A receptor may cross the horizon (its lower part sees nothing). */
	src_edge = g->theta + 0.5 * g->src[0];
	if (src_edge >= 90.0)
		return err_set(e, ERR_INPUT, "source aperture reaches %g degrees: "
			"beyond the horizon", src_edge);
	rec_lo = g->theta - offset;
	rec_hi = g->theta + offset;
	if (rec_lo <= -90.0 || rec_hi >= 90.0)
		return err_set(e, ERR_INPUT, "receptor offset %g puts a receptor "
			"centre at %g degrees: below the horizon", offset,
			rec_hi >= 90.0 ? rec_hi : rec_lo);
	return ERR_OK;
}
