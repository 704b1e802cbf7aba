/* bundleparts.c - reading a bundle's list of its parts (bundleparts.h):
 * the .tar.gz is walked with libarchive, in memory, for TOP/bundle.json
 * (capped), which jansson reads.  Nothing is extracted. */
#include <stdlib.h>
#include <string.h>

#include <archive.h>
#include <archive_entry.h>
#include <jansson.h>

#include "ingest/bundleparts.h"

int
tr_ingest_bundle_parts(const void *data, size_t len, json_t **out,
    struct tr_err *err)
{
	struct archive *a;
	struct archive_entry *e;
	json_error_t je;
	char *buf = NULL;
	int rc = TR_ENOTFOUND;

	*out = NULL;
	if ((a = archive_read_new()) == NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	archive_read_support_filter_gzip(a);
	archive_read_support_format_tar(a);
	if (archive_read_open_memory(a, data, len) != ARCHIVE_OK) {
		rc = tr_err_set(err, TR_EPARSE, "not a bundle: %s",
		    archive_error_string(a));
		goto done;
	}
	while (archive_read_next_header(a, &e) == ARCHIVE_OK) {
		const char *p = archive_entry_pathname(e), *slash;
		la_int64_t n = archive_entry_size(e);

		/* TOP/bundle.json, one level down */
		if (p == NULL || (slash = strchr(p, '/')) == NULL ||
		    strcmp(slash + 1, "bundle.json") != 0)
			continue;
		if (n < 0 || n > TR_BUNDLE_PARTS_MAX) {
			rc = tr_err_set(err, TR_ETOOBIG, "bundle.json is larger "
			    "than %d bytes", TR_BUNDLE_PARTS_MAX);
			goto done;
		}
		if ((buf = malloc((size_t)n + 1)) == NULL) {
			rc = tr_err_set(err, TR_ENOMEM, "out of memory");
			goto done;
		}
		if (archive_read_data(a, buf, (size_t)n) != (la_ssize_t)n) {
			rc = tr_err_set(err, TR_EPARSE, "bundle.json: %s",
			    archive_error_string(a));
			goto done;
		}
		buf[n] = '\0';
		if ((*out = json_loadb(buf, (size_t)n, JSON_REJECT_DUPLICATES,
		    &je)) == NULL || !json_is_object(*out)) {
			json_decref(*out);
			*out = NULL;
			rc = tr_err_set(err, TR_EPARSE, "bundle.json:%d:%d: %s",
			    je.line, je.column, je.text);
			goto done;
		}
		rc = 0;
		goto done;
	}
	rc = tr_err_set(err, TR_ENOTFOUND, "the bundle has no bundle.json");
done:
	free(buf);
	archive_read_free(a);
	return rc;
}
