/* export.h - writers: a stored version in, files in memory out.  Never
 * touches the database or the file system; the caller writes the files
 * (atomically) and records their hashes.  Every writer is deterministic:
 * the same version and transreg version give the same bytes (no clock,
 * no locale, no addresses). */
#ifndef TR_EXPORT_EXPORT_H
#define TR_EXPORT_EXPORT_H

#include <stddef.h>

#include "common/buf.h"
#include "common/err.h"
#include "common/model.h"
#include "qa/qa.h"

#define TR_EXPORT_MAX_FILES	256	/* per format (a report has one
					 * plot per incidence) */
#define TR_EXPORT_MAX_BYTES	(256UL << 20)	/* per file */

enum tr_export_flags {
	TR_EXPORT_CLASSIC = 1 << 0	/* Radiance: the textbook inversion,
					 * without Fresnel compensation */
};

/* What a writer is given.  qa is a run of the default profile over the
 * same data (derived quantities, verdicts). */
struct tr_export_ctx {
	const struct tr_submission *sub;
	const char	*slug;
	int		 version;
	const char	*status;
	const char	*created_at;	/* the version's own creation time */
	const struct tr_qa_run *qa;
	int		 flags;
};

struct tr_export_file {
	char		 name[160];	/* file name, no directory */
	const char	*media_type;	/* for HTTP later: "text/plain" ... */
	struct tr_buf	 data;
};

struct tr_export_out {
	size_t			n;
	struct tr_export_file	file[TR_EXPORT_MAX_FILES];
};

struct tr_export_format {
	const char	*name;		/* "trans-normal" */
	int		 version;	/* of the format's layout and rules */
	const char	*summary;
	const char	*use;		/* what a practitioner takes it for */
	int		(*write)(const struct tr_export_ctx *ctx,
			    struct tr_export_out *out, struct tr_err *err);
};

/* The formats, ending with name == NULL. */
extern const struct tr_export_format tr_export_formats[];

/* The format called name, or NULL. */
const struct tr_export_format *tr_export_format_find(const char *name);

/* Run format fmt on ctx into *out (initialised here; release with
 * tr_export_out_release whatever the return value). */
int	tr_export_run(const struct tr_export_format *fmt,
	    const struct tr_export_ctx *ctx, struct tr_export_out *out,
	    struct tr_err *err);

/* Add a file called name to out; *buf gets its (empty) buffer, capped at
 * TR_EXPORT_MAX_BYTES.  TR_ETOOBIG past TR_EXPORT_MAX_FILES. */
int	tr_export_out_add(struct tr_export_out *out, const char *name,
	    const char *media_type, struct tr_buf **buf, struct tr_err *err);
void	tr_export_out_release(struct tr_export_out *out);

/* The base of every file name: "SLUG-vN". */
void	tr_export_basename(const struct tr_export_ctx *ctx, char *buf,
	    size_t len);

/* Append the identification block every export carries, one line each,
 * every line starting with prefix ("# " for Radiance files): product,
 * version, status, manufacturer, export format and its version, transreg
 * version, the version's content hash and creation time. */
int	tr_export_header(const struct tr_export_ctx *ctx,
	    const struct tr_export_format *fmt, const char *prefix,
	    struct tr_buf *b, struct tr_err *err);

#endif
