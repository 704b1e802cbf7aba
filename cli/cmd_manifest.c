/* cmd_manifest.c - transreg manifest init [--out FILE] [--force] FILE...:
 * write a starting manifest for data files: one measurement per file (the
 * PAB-Opto files of one kind together), its kind and format guessed from
 * the file's content (ingest/detect.c), every required key present and
 * empty, so that 'transreg check --files' then names what to fill in. */
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <jansson.h>

#include "cli/cli.h"
#include "common/buf.h"
#include "ingest/ingest.h"

/* The provenance keys of docs/manifest.md, empty: strings "", numbers
 * null (absent).  Gonio sets also get the instrument's geometry. */
static json_t *
provenance(int gonio)
{
	json_t *p = json_pack("{s:s, s:s, s:s, s:s, s:s, s:s, s:s, s:s, s:n}",
	    "lab", "", "instrument", "", "method", "", "operator", "",
	    "measured_on", "", "sample_id", "", "sample_size", "",
	    "orientation", "", "relative_uncertainty");

	if (p != NULL && gonio) {
		json_object_set_new(p, "illuminated_diameter_mm", json_null());
		json_object_set_new(p, "detector_solid_angle_sr", json_null());
		json_object_set_new(p, "detection_limit", json_null());
	}
	return p;
}

/* Add path to the measurement of kind/format that takes many files, or
 * make a new measurement. */
static int
add(json_t *meas, const struct tr_ingest_guess *g, const char *path)
{
	size_t i;
	json_t *m, *v;
	int gonio = strcmp(g->kind, "btdf") == 0 ||
	    strcmp(g->kind, "brdf") == 0;

	if (strcmp(g->format, "pab-opto") == 0) {
		json_array_foreach(meas, i, m) {
			v = json_object_get(m, "files");
			if (v != NULL && strcmp(json_string_value(json_object_get(
			    m, "kind")), g->kind) == 0 && strcmp(
			    json_string_value(json_object_get(m, "format")),
			    g->format) == 0)
				return json_array_append_new(v,
				    json_string(path));
		}
	}
	m = json_pack("{s:s}", "kind", g->kind);
	if (m == NULL)
		return -1;
	if (strcmp(g->format, "bsdf-xml") != 0)
		json_object_set_new(m, "side", json_string("front"));
	json_object_set_new(m, "format", json_string(g->format));
	if (strcmp(g->format, "pab-opto") == 0)
		json_object_set_new(m, "files", json_pack("[s]", path));
	else
		json_object_set_new(m, "file", json_string(path));
	json_object_set_new(m, "provenance", provenance(gonio));
	return json_array_append_new(meas, m);
}

static int
init(const char *out, int force, int argc, char **argv)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_ingest_guess g;
	struct tr_buf b;
	struct stat st;
	json_t *root, *meas, *m;
	const char *slash;
	char *text;
	size_t dlen, k;
	int i, rc = CLI_EXIT_OK;

	/* The manifest names its files relative to its own directory. */
	slash = strrchr(out, '/');
	dlen = slash != NULL ? (size_t)(slash - out) + 1 : 0;
	for (i = 0; i < argc; i++)
		if (argv[i][0] == '/' || strncmp(argv[i], out, dlen) != 0 ||
		    strstr(argv[i], "..") != NULL)
			return cli_error(CLI_EXIT_FAIL, "%s: not below the "
			    "manifest's directory '%.*s' (a manifest names its "
			    "files relative to itself)", argv[i], dlen ?
			    (int)dlen : 1, dlen ? out : ".");
	if (!force && stat(out, &st) == 0)
		return cli_error(CLI_EXIT_FAIL, "%s exists (--force to "
		    "overwrite it)", out);
	meas = json_array();
	for (i = 0; i < argc && rc == CLI_EXIT_OK; i++) {
		tr_buf_init(&b, TR_MAX_FILE_BYTES);
		if (tr_file_read(argv[i], TR_MAX_FILE_BYTES, &b, &err) < 0)
			rc = cli_fail(&err);
		else if (tr_ingest_detect(argv[i], b.data, b.len, &g) < 0)
			rc = cli_error(CLI_EXIT_FAIL, "%s: not a file transreg "
			    "reads (a BSDF XML file, a PAB-Opto file, a "
			    "sphere-curve CSV or a sector grid; docs/formats.md)",
			    argv[i]);
		else {
			if (g.ambiguous)
				fprintf(stderr, "transreg: %s: %s: taken as "
				    "kind '%s' (change it if it is a "
				    "reflection measurement)\n", argv[i],
				    g.what, g.kind);
			if (add(meas, &g, argv[i] + dlen) < 0)
				rc = cli_error(CLI_EXIT_FAIL, "out of memory");
		}
		tr_buf_release(&b);
	}
	if (rc != CLI_EXIT_OK) {
		json_decref(meas);
		return rc;
	}
	json_array_foreach(meas, k, m) {
		json_t *files = json_object_get(m, "files");

		fprintf(stderr, "transreg: measurement %zu: %s, %s, %zu "
		    "file%s\n", k + 1, json_string_value(json_object_get(m,
		    "kind")), json_string_value(json_object_get(m, "format")),
		    files ? json_array_size(files) : 1, files &&
		    json_array_size(files) != 1 ? "s" : "");
	}
	root = json_pack("{s:s, s:{s:s, s:s, s:s}, s:{s:s, s:s, s:s, s:n, "
	    "s:s}, s:s, s:o}", "format", "transreg-submission/1",
	    "manufacturer", "slug", "", "name", "", "contact", "",
	    "product", "slug", "", "name", "", "type", "", "thickness_mm",
	    "description", "", "note", "", "measurements", meas);
	text = root ? json_dumps(root, JSON_INDENT(2) | JSON_PRESERVE_ORDER) :
	    NULL;
	json_decref(root);
	if (text == NULL)
		return cli_error(CLI_EXIT_FAIL, "out of memory");
	if (strcmp(out, "-") == 0)
		printf("%s\n", text);
	else {
		tr_buf_init(&b, 0);
		if (tr_buf_printf(&b, &err, "%s\n", text) < 0 ||
		    tr_file_write_atomic(out, b.data, b.len, &err) < 0)
			rc = cli_fail(&err);
		else
			fprintf(stderr, "transreg: wrote %s: fill in the empty "
			    "keys (docs/manifest.md), then run 'transreg check "
			    "--files %s'\n", out, out);
		tr_buf_release(&b);
	}
	free(text);
	return rc;
}

/* When what was given as a manifest is a data file, say what a manifest
 * is and how to start one. */
void
cli_not_a_manifest(const char *path)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_ingest_guess g;
	struct tr_buf b;

	tr_buf_init(&b, TR_MAX_FILE_BYTES);
	if (tr_file_read(path, TR_MAX_FILE_BYTES, &b, &err) == 0 &&
	    tr_ingest_detect(path, b.data, b.len, &g) == 0)
		fprintf(stderr, "transreg: %s is %s, not a manifest.  A "
		    "submission is a manifest.json that names its data files "
		    "(%s, format '%s' here), the product and the provenance "
		    "of each measurement (docs/manifest.md).  Start one "
		    "with\n  transreg manifest init %s\nthen fill in its "
		    "empty keys and run 'transreg check --files "
		    "manifest.json'.\n", path,
		    g.what, g.kind, g.format, path);
	tr_buf_release(&b);
}

int
cmd_manifest(int argc, char **argv, struct cli_ctx *ctx)
{
	static const struct option opts[] = {
		{ "out", required_argument, NULL, 'o' },
		{ "force", no_argument, NULL, 'f' },
		{ NULL, 0, NULL, 0 }
	};
	const char *out = "manifest.json";
	int c, force = 0;

	(void)ctx;
	if (argc < 2 || strcmp(argv[1], "init") != 0)
		return cli_usage_error("manifest", "the only subcommand is "
		    "'init'");
	argc--;
	argv++;
	while ((c = getopt_long(argc, argv, "", opts, NULL)) != -1) {
		switch (c) {
		case 'o': out = optarg; break;
		case 'f': force = 1; break;
		default: return cli_usage_error("manifest", "bad option");
		}
	}
	if (optind >= argc)
		return cli_usage_error("manifest", "no data file given");
	return init(out, force, argc - optind, argv + optind);
}
