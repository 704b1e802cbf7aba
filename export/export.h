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
	TR_EXPORT_CLASSIC = 1 << 0,	/* Radiance: the textbook inversion,
					 * without Fresnel compensation */
	TR_EXPORT_LOW = 1 << 1,		/* the -1 sigma variant: every
					 * transmittance and reflectance at
					 * (1 - u); file names end "-low" */
	TR_EXPORT_HIGH = 1 << 2		/* the +1 sigma variant ("-high") */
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
	struct tr_export_memo *memo;	/* NULL, or the outputs already
					 * made from this context */
	const struct tr_export_keep *keep;	/* NULL, or where outputs
					 * made before are kept */
	int		 serial;	/* 0: a writer may make parts on a
					 * second thread (bsdf-xml's
					 * incidences, the bundle's gzip);
					 * 1: all on the calling thread.  The
					 * bytes are the same either way */
};

/* Outputs kept from earlier runs (the registry's export cache, which
 * app/export.c provides; export/ never touches the database).  get
 * fills *out (initialised by the caller) with format f's output from
 * the context it was given with (flags: ctx->flags) and returns 1, or
 * returns 0 when none is kept (*out left empty); put is told of each
 * output made (it may keep it or not).  Both are called by every run
 * that goes through tr_export__other or tr_export_run_kept. */
struct tr_export_format;
struct tr_export_out;
struct tr_export_keep {
	int	(*get)(void *arg, const struct tr_export_format *f, int flags,
		    struct tr_export_out *out);
	void	(*put)(void *arg, const struct tr_export_format *f, int flags,
		    const struct tr_export_out *out);
	void	*arg;
};

/* The outputs of the formats made so far from one context, so that a
 * writer that embeds or lists others (the bundle, the JSON record, the
 * scene) takes what another one of them already made instead of making
 * it again: each writer's output depends on the context alone.  Filled
 * by the writers through ctx->memo; tr_export_memo_release frees it. */
#define TR_EXPORT_MAX_FORMATS	16
struct tr_export_memo {
	struct tr_export_memo_row {
		int		 done, rc;
		struct tr_err	 why;
		struct tr_export_out *out;
	} row[TR_EXPORT_MAX_FORMATS];
};
void	tr_export_memo_init(struct tr_export_memo *m);
void	tr_export_memo_release(struct tr_export_memo *m);	/* NULL: no-op */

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
	unsigned	 qa_need;	/* what it reads of ctx->qa: a
					 * tr_qa_run_some mask */
};

/* The formats, ending with name == NULL. */
extern const struct tr_export_format tr_export_formats[];

/* The format called name, or NULL. */
const struct tr_export_format *tr_export_format_find(const char *name);

/* Run format fmt on ctx into *out (initialised here; release with
 * tr_export_out_release whatever the return value).  A variant
 * (TR_EXPORT_LOW or HIGH) is made only by the formats for which
 * tr_export_format_has_variants() is 1: TR_EUSAGE for the others. */
int	tr_export_run(const struct tr_export_format *fmt,
	    const struct tr_export_ctx *ctx, struct tr_export_out *out,
	    struct tr_err *err);

/* The same, through ctx->memo and ctx->keep when set: an output made
 * already from this context (the memo) or kept from an earlier run (keep)
 * is copied into *out instead of being made again, and one made here is
 * added to both.  Returns what tr_export_run returned. */
int	tr_export_run_kept(const struct tr_export_format *fmt,
	    const struct tr_export_ctx *ctx, struct tr_export_out *out,
	    struct tr_err *err);

/* 1 when fmt writes -1/+1 sigma variants (trans-normal, trans-diffuse,
 * transdata, bsdf-xml, bsdf-ttree, scene), else 0. */
int	tr_export_format_has_variants(const struct tr_export_format *fmt);

/* 1 when fmt reads the raw files' contents (bundle: it packs them), so
 * that the version is to be loaded with TR_DB_LOAD_RAW; else 0 (the
 * others read at most their names, sizes and hashes). */
int	tr_export_format_needs_raw(const struct tr_export_format *fmt);

/* Add a file called name to out; *buf gets its (empty) buffer, capped at
 * TR_EXPORT_MAX_BYTES.  TR_ETOOBIG past TR_EXPORT_MAX_FILES. */
int	tr_export_out_add(struct tr_export_out *out, const char *name,
	    const char *media_type, struct tr_buf **buf, struct tr_err *err);
void	tr_export_out_release(struct tr_export_out *out);

/* The base of every file name: "SLUG-vN", "SLUG-vN-low" or
 * "SLUG-vN-high" for a variant. */
void	tr_export_basename(const struct tr_export_ctx *ctx, char *buf,
	    size_t len);
/* The same from its parts: flags 0 or a variant (TR_EXPORT_LOW,
 * TR_EXPORT_HIGH). */
void	tr_export_basename_of(const char *slug, int version, int flags,
	    char *buf, size_t len);

/* Append the identification block every export carries, one line each,
 * every line starting with prefix ("# " for Radiance files): product,
 * version, status, manufacturer, export format and its version, transreg
 * version, the version's content hash and creation time, then the
 * relative uncertainty of its transmittance and reflectance and its
 * variant (export/uncert.c). */
int	tr_export_header(const struct tr_export_ctx *ctx,
	    const struct tr_export_format *fmt, const char *prefix,
	    struct tr_buf *b, struct tr_err *err);

#endif
