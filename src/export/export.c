/*
 * export.c -- glTF, Mitsuba 3 and pbrt-v4 materials from fitted model
 * instances.
 */
#include "export.h"

#include <errno.h>
#include <stdlib.h>
#include <math.h>
#include <string.h>

#include "radout/radw.h"

const char *const export_format_names[] = { "radiance", "gltf", "mitsuba",
	"pbrt", NULL };

int
export_format_find(const char *name, int *fmt, err_rec *e)
{
	int i;

	for (i = 0; i < 4; i++)
		if (strcmp(name, export_format_names[i]) == 0) {
			*fmt = i;
			return ERR_OK;
		}
	return err_set(e, ERR_INPUT, "unknown format '%s' (radiance, gltf, "
	    "mitsuba, pbrt)", name);
}

const char *
export_format_name(int fmt)
{
	return fmt >= 0 && fmt < 4 ? export_format_names[fmt] : "?";
}

const char *
export_model(int fmt, int metal)
{
	switch (fmt) {
	case EXPORT_GLTF:
		return metal ? "gltf-metal" : "gltf";
	case EXPORT_MITSUBA:
		return metal ? "metal-ggx" : "mitsuba-ggx";
	case EXPORT_PBRT:
		return metal ? NULL : "pbrt-coated";
	default:
		return NULL;
	}
}

static int
is(const brdf_inst *b, const char *name)
{
	return strcmp(b->model->name, name) == 0;
}

int
export_check(int fmt, const brdf_inst *b, err_rec *e)
{
	static const char *const writes[] = { NULL, "gltf, gltf-metal",
		"mitsuba-ggx, mitsuba-beckmann, metal-ggx", "pbrt-coated" };
	int ok = 0;

	switch (fmt) {
	case EXPORT_GLTF:
		ok = is(b, "gltf") || is(b, "gltf-metal");
		break;
	case EXPORT_MITSUBA:
		ok = is(b, "mitsuba-ggx") || is(b, "mitsuba-beckmann") ||
		    is(b, "metal-ggx");
		break;
	case EXPORT_PBRT:
		ok = is(b, "pbrt-coated");
		break;
	default:
		return err_set(e, ERR_INPUT, "export: no writer for format %s",
		    export_format_name(fmt));
	}
	if (!ok)
		return err_set(e, ERR_INPUT, "-format %s writes the models %s, "
		    "not %s", export_format_name(fmt), writes[fmt], b->model->name);
	if (b->metal || b->spec != 1.0)
		return err_set(e, ERR_INPUT, "%s: the model is the whole BRDF: "
		    "specularity 1, no -metal", b->model->name);
	{
		double w[3], y;
		int k = b->model->whole_param - 1;

		brdf_weights(BRDF_WEIGHT_SRGB, w);
		y = w[0] * b->colour[0] + w[1] * b->colour[1] + w[2] * b->colour[2];
		if (k >= 0 && fabs(b->p[k] - y) > 1e-9)
			return err_set(e, ERR_INPUT, "%s: %s %g is not the colour's "
			    "luminance %g, which is all the file carries",
			    b->model->name, b->model->params[k].name, b->p[k], y);
	}
	return ERR_OK;
}

static int
failed(FILE *fp, err_rec *e)
{
	if (!ferror(fp))
		return ERR_OK;
	if (errno == 0)
		errno = EIO;
	return err_set(e, ERR_SYSTEM, "cannot write the material: %s",
	    strerror(errno));
}

/* ---- glTF --------------------------------------------------------------- */

static void
json_string(FILE *fp, const char *s, size_t n)
{
	size_t i;

	fputc('"', fp);
	for (i = 0; i < n; i++) {
		unsigned char c = (unsigned char)s[i];

		if (c == '"' || c == '\\')
			fprintf(fp, "\\%c", c);
		else if (c < 0x20)
			fprintf(fp, "\\u%04x", c);
		else
			fputc(c, fp);
	}
	fputc('"', fp);
}

static int
write_gltf(FILE *fp, const brdf_inst *b, const char *id, const char *comment,
	err_rec *e)
{
	int metal = is(b, "gltf-metal");
	double w = metal ? 1.0 : b->p[1], ior = metal ? 1.5 : b->p[2];
	int spec = w != 1.0, has_ior = ior != 1.5;

	fprintf(fp, "{\n  \"asset\": { \"version\": \"2.0\", \"generator\": "
	    "\"gonio\" },\n");
	if (spec || has_ior)
		fprintf(fp, "  \"extensionsUsed\": [ %s%s%s ],\n", spec ?
		    "\"KHR_materials_specular\"" : "", spec && has_ior ? ", " : "",
		    has_ior ? "\"KHR_materials_ior\"" : "");
	fprintf(fp, "  \"materials\": [ {\n    \"name\": ");
	json_string(fp, id, strlen(id));
	fprintf(fp, ",\n");
	if (comment != NULL) {
		const char *s = comment;

		fprintf(fp, "    \"extras\": { \"gonio\": [");
		while (*s) {
			size_t n = strcspn(s, "\n");

			fprintf(fp, "%s\n      ", s == comment ? "" : ",");
			json_string(fp, s, n);
			s += n + (s[n] == '\n');
		}
		fprintf(fp, " ] },\n");
	}
	fprintf(fp, "    \"pbrMetallicRoughness\": {\n      \"baseColorFactor\": "
	    "[ %.9g, %.9g, %.9g, 1 ],\n      \"metallicFactor\": %d,\n      "
	    "\"roughnessFactor\": %.9g\n    }", b->colour[0], b->colour[1],
	    b->colour[2], metal, b->p[0]);
	if (spec || has_ior) {
		fprintf(fp, ",\n    \"extensions\": {");
		if (spec)
			fprintf(fp, "\n      \"KHR_materials_specular\": { "
			    "\"specularFactor\": %.9g }%s", w, has_ior ? "," : "");
		if (has_ior)
			fprintf(fp, "\n      \"KHR_materials_ior\": { \"ior\": %.9g }",
			    ior);
		fprintf(fp, "\n    }");
	}
	fprintf(fp, "\n  } ]\n}\n");
	return failed(fp, e);
}

/* ---- Mitsuba 3 ---------------------------------------------------------- */

/* A comment line: "--" may not appear in an XML comment. */
static void
xml_comment(FILE *fp, const char *s, size_t n)
{
	size_t i;

	fprintf(fp, "<!-- ");
	for (i = 0; i < n; i++)
		fputc(s[i] == '-' && i + 1 < n && s[i + 1] == '-' ? '=' : s[i], fp);
	fprintf(fp, " -->\n");
}

static int
write_mitsuba(FILE *fp, const brdf_inst *b, const char *id,
	const char *comment, err_rec *e)
{
	int metal = is(b, "metal-ggx");
	int smooth = b->p[0] <= b->model->params[0].lo;
	const char *s = comment;

	fprintf(fp, "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n");
	while (s != NULL && *s) {
		size_t n = strcspn(s, "\n");

		xml_comment(fp, s, n);
		s += n + (s[n] == '\n');
	}
	fprintf(fp, "<scene version=\"3.0.0\">\n    <bsdf type=\"%s%s\" "
	    "id=\"%s\">\n", smooth ? "" : "rough", metal ? "conductor" :
	    "plastic", id);
	if (!smooth)
		fprintf(fp, "        <string name=\"distribution\" value=\"%s\"/>\n"
		    "        <float name=\"alpha\" value=\"%.9g\"/>\n",
		    is(b, "mitsuba-beckmann") ? "beckmann" : "ggx", b->p[0]);
	if (metal) {
		fprintf(fp, "        <string name=\"material\" value=\"none\"/>\n"
		    "        <rgb name=\"specular_reflectance\" value=\"%.9g, %.9g, "
		    "%.9g\"/>\n", b->colour[0], b->colour[1], b->colour[2]);
	} else {
		fprintf(fp, "        <float name=\"int_ior\" value=\"%.9g\"/>\n"
		    "        <float name=\"ext_ior\" value=\"1\"/>\n"
		    "        <rgb name=\"diffuse_reflectance\" value=\"%.9g, %.9g, "
		    "%.9g\"/>\n", b->p[2], b->colour[0], b->colour[1],
		    b->colour[2]);
		if (b->p[1] != 1.0)
			fprintf(fp, "        <float name=\"specular_reflectance\" "
			    "value=\"%.9g\"/>\n", b->p[1]);
		fprintf(fp, "        <boolean name=\"nonlinear\" value=\"false\"/>\n");
	}
	fprintf(fp, "    </bsdf>\n</scene>\n");
	return failed(fp, e);
}

/* ---- pbrt-v4 ------------------------------------------------------------ */

static int
write_pbrt(FILE *fp, const brdf_inst *b, const char *id, const char *comment,
	err_rec *e)
{
	const char *s = comment;

	while (s != NULL && *s) {
		size_t n = strcspn(s, "\n");

		fprintf(fp, "# %.*s\n", (int)n, s);
		s += n + (s[n] == '\n');
	}
	fprintf(fp, "MakeNamedMaterial \"%s\"\n"
	    "    \"string type\" \"coateddiffuse\"\n"
	    "    \"rgb reflectance\" [ %.9g %.9g %.9g ]\n"
	    "    \"float roughness\" [ %.9g ]\n"
	    "    \"float eta\" [ %.9g ]\n"
	    "    \"bool remaproughness\" false\n", id, b->colour[0],
	    b->colour[1], b->colour[2], b->p[0], b->p[1]);
	return failed(fp, e);
}

int
export_write(FILE *fp, int fmt, const brdf_inst *b, const char *id,
	const char *comment, err_rec *e)
{
	int rc;

	if ((rc = radw_check_word("name", id, e)) != ERR_OK ||
	    (rc = export_check(fmt, b, e)) != ERR_OK)
		return rc;
	if (strpbrk(id, "<>&\\") != NULL)
		return err_set(e, ERR_INPUT, "name '%s': no <, >, & or \\ in "
		    "the names of the other formats", id);
	switch (fmt) {
	case EXPORT_GLTF:
		return write_gltf(fp, b, id, comment, e);
	case EXPORT_MITSUBA:
		return write_mitsuba(fp, b, id, comment, e);
	default:
		return write_pbrt(fp, b, id, comment, e);
	}
}

int
export_prepare(int fmt, int model_default, const char **model, int *metal,
	int ntargets, const char **fit_list, err_rec *e)
{
	static const char *const second[] = { NULL, "rough,ior", "rough,eta",
		"rough,eta" };
	const char *m = export_model(fmt, *metal);

	if (model_default) {
		if (m == NULL)
			return err_set(e, ERR_INPUT, "-format %s writes no metal yet",
			    export_format_name(fmt));
		*model = m;
	}
	*metal = 0;
	if (ntargets == 2 && *fit_list == NULL && fmt > 0 && fmt < 4 &&
	    (strcmp(*model, "metal-ggx") != 0 && strcmp(*model, "gltf-metal") != 0))
		*fit_list = second[fmt];
	return ERR_OK;
}

int
export_write_fit(FILE *fp, int fmt, const fit_summary *sum,
	const fit_opts *o, const char *id, const char *cmd, err_rec *e)
{
	size_t len = strlen(cmd) + 1, n;
	char *text, line[256];
	int k, rc;

	for (k = 0; k < sum->n; k++)
		len += sizeof line + 1;
	if ((text = malloc(len)) == NULL)
		return err_set(e, ERR_NOMEM, "out of memory");
	n = (size_t)snprintf(text, len, "%s", cmd);
	for (k = 0; k < sum->n; k++) {
		fit_summary_line(sum, k, o, line, sizeof line);
		n += (size_t)snprintf(text + n, len - n, "\n%s", line);
	}
	rc = export_write(fp, fmt, &sum->material, id, text, e);
	free(text);
	return rc;
}
