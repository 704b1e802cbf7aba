/* server_int.h - inside server/: the request and response every handler
 * works on, the per-thread database slots, and the helpers that answer
 * (JSON errors with their stable codes, HTML pages). */
#ifndef TR_SERVER_SERVER_INT_H
#define TR_SERVER_SERVER_INT_H

#include <pthread.h>
#include <stddef.h>

#include "app/app.h"
#include "common/bcache.h"
#include "common/buf.h"
#include "common/err.h"
#include "db/db.h"
#include "server/reqparse.h"
#include "server/server.h"

struct MHD_Connection;
struct json_t;

struct tr_export_out;
struct tr_report_map;
struct tr_export_format;

/* One database connection, owned by the worker thread that first used
 * it: SQLite connections are never shared between threads.  The slot
 * also keeps the last QA report that thread built (the product page's
 * plots are fetched one request each) and its recent export downloads:
 * a stored version never changes, so slug@version (with the status,
 * which exports state) is a valid key for as long as the server runs. */
#define TR_SRV_OVW_ENTRIES		32
#define TR_SRV_EXP_CACHE_ENTRIES	16
#define TR_SRV_EXP_CACHE_BYTES		(64UL << 20)
struct tr_slot {
	int			 used;
	pthread_t		 owner;
	struct tr_db		*db;
	char			 rep_key[160];	/* "slug@version" */
	struct tr_export_out	*rep;
	struct tr_report_map	*rep_maps;	/* its polar plots, malloc'ed */
	size_t			 rep_n_maps;
	int			 rep_full;	/* 1: with its PNG and EXR
						 * maps; 0: the page's plan,
						 * without them */
	/* The product page's numbers of a version (a QA run each under
	 * the default profile: they never change for a version), keyed
	 * "slug@version", the oldest replaced first; verdict is static. */
	struct {
		char		 key[160];
		double		 t0, tdd, rdh;
		const char	*verdict;
	}			 ovw[TR_SRV_OVW_ENTRIES];
	size_t			 ovw_next;
	/* Export downloads, least recently used out first, keyed by what
	 * their bytes depend on: "slug@version/format[-variant]/" and the
	 * export cache's key (server/download.c); the tag is the ETag.
	 * exp_memo: the last version's head and key inputs (one
	 * statement a request, compared with the last row), the key's
	 * base and the keys made from it (app/app.h). */
	struct tr_bcache	 exp;
	struct tr_app_key_memo	 exp_memo;
};

/* One TCP connection (libmicrohttpd's socket context), in the
 * server's list from accept to close: where its current request is, and
 * since when, for the deadlines and the reserve (http.c). */
enum { TR_PH_HEAD, TR_PH_BODY, TR_PH_ANSWER };
struct tr_conn {
	struct tr_conn		*prev, *next;	/* oldest first */
	int			 fd;
	int			 phase;		/* TR_PH_* */
	double			 since;		/* monotonic seconds */
	int			 cut;		/* shut down by the server */
};

struct tr_server {
	struct tr_server_opts	 o;
	pthread_mutex_t		 lock;		/* guards slot assignment */
	size_t			 n_slots;
	struct tr_slot		*slots;
	/* Guards what follows: the open connections and the bytes that
	 * submissions being received have reserved. */
	pthread_mutex_t		 conn_lock;
	struct tr_conn		*conn_head, *conn_tail;
	size_t			 n_conns;
	unsigned long long	 upload_reserved;
};

struct tr_req {
	struct tr_server	*srv;
	struct MHD_Connection	*conn;
	struct tr_slot		*slot;		/* this thread's */
	struct tr_db		*db;		/* slot->db */
	const char		*method;
	const char		*url;
	int			 head;		/* HEAD: no body sent */
	struct tr_conn		*tc;		/* its connection, or NULL */
	enum tr_route_kind	 kind;
	struct tr_buf		 body;		/* bodies but submissions' */
	int			 body_fd;	/* a submission's: a temporary
						 * file (unlinked), or -1 */
	unsigned long long	 body_n;	/* bytes in body_fd */
	int			 body_err;	/* writing body_fd failed */
	unsigned long long	 reserved;	/* of srv->upload_reserved */
	size_t			 body_cap;
	int			 too_big;	/* body over the cap */
	int			 started;
	size_t			 n_seg;
	char			*seg[TR_REQ_MAX_SEGS];
	char			 path[TR_REQ_MAX_PATH]; /* url split into seg[] */
	struct tr_principal	 who;
};

struct tr_resp {
	unsigned	 status;
	const char	*ctype;
	unsigned char	*data;			/* malloc'ed */
	size_t		 len;
	char		 etag[80];
	char		 location[512];
	char		 disposition[320];
	const char	*allow;			/* 405 */
	int		 www_auth;		/* 401 */
	const char	*cache;			/* Cache-Control */
};

/* ---- http.c ---- */

/* A query argument of the request, or NULL. */
const char	*tr_srv__arg(struct tr_req *r, const char *name);
/* Every value of query argument name, in order, into vals (at most max;
 * borrowed for the request); returns how many there are, which may
 * exceed max. */
size_t		 tr_srv__args(struct tr_req *r, const char *name,
		    const char **vals, size_t max);
/* A request header, or NULL. */
const char	*tr_srv__header(struct tr_req *r, const char *name);
/* Authenticate the request's bearer token into r->who (anonymous when
 * there is none).  On failure fills resp with 401 and returns -1. */
int		 tr_srv__auth(struct tr_req *r, struct tr_resp *resp);

/* ---- resp.c: answers ---- */

/* JSON body of j (reference taken); status as given. */
void	tr_srv__json(struct tr_resp *resp, unsigned status,
	    struct json_t *j);
/* {"error": {"code": code, "message": ...}}. */
void	tr_srv__error(struct tr_resp *resp, unsigned status,
	    const char *code, const char *fmt, ...)
	    __attribute__((format(printf, 4, 5)));
/* The one mapping of the library's TR_E* codes to HTTP statuses and
 * error codes, with err's text (where: msg) as the message. */
void	tr_srv__from_err(struct tr_resp *resp, const struct tr_err *err);
/* Take b's bytes as the body (b is left empty). */
void	tr_srv__take(struct tr_resp *resp, unsigned status,
	    const char *ctype, struct tr_buf *b);
/* Copy n bytes as the body. */
int	tr_srv__copy(struct tr_resp *resp, unsigned status,
	    const char *ctype, const void *p, size_t n);
/* Whether an If-None-Match header value (may be NULL) names etag, or
 * is "*". */
int	tr_srv__etag_matches(const char *inm, const char *etag);
/* Parse a version number segment: 1..1000000, else -1. */
int	tr_srv__parse_version(const char *s);

/* ---- api.c: /api/v1/ ---- */

void	tr_api_health(struct tr_req *r, struct tr_resp *resp);
void	tr_api_products(struct tr_req *r, struct tr_resp *resp);
void	tr_api_product(struct tr_req *r, struct tr_resp *resp,
	    const char *slug);
void	tr_api_version(struct tr_req *r, struct tr_resp *resp,
	    const char *slug, int version);
/* release.c: a version's release statement (sig: its .minisig). */
void	tr_api_release(struct tr_req *r, struct tr_resp *resp,
	    const char *slug, int version, int sig);
void	tr_api_review(struct tr_req *r, struct tr_resp *resp,
	    const char *slug, int version);
void	tr_api_submit(struct tr_req *r, struct tr_resp *resp);
/* What a submission needs from its head alone (a manufacturer or admin
 * token, gzip or tar): checked before any of the body is read.  Returns
 * 0, or -1 with resp filled (401, 403, 415). */
int	tr_api_submit_head(struct tr_req *r, struct tr_resp *resp);
/* 401 unless the request has a token. */
int	tr_api_need_token(struct tr_req *r, struct tr_resp *resp);
/* Parse the catalog's query arguments into q (strings borrowed from
 * the request).  On a bad value fills resp with 400 and returns -1. */
struct tr_search;
int	tr_api_search_args(struct tr_req *r, struct tr_search *q,
	    struct tr_resp *resp);

/* ---- mirror.c: exports mirrored from another registry ---- */

/* Serve format (sig: its .minisig) of slug@version if this registry
 * mirrors it: 1 with resp filled, 0 if it does not. */
int	tr_srv_mirror_export(struct tr_req *r, struct tr_resp *resp,
	    const char *slug, int version, const char *format, int sig);

/* ---- keys.c: GET /api/v1/keys ---- */

void	tr_api_keys(struct tr_req *r, struct tr_resp *resp);

/* ---- download.c: exports (FORMAT.minisig: their signatures) ---- */

/* The size of the download of fmt of slug@version in status (this
 * worker's cache, the export records, else built as a download would
 * be).  0, or -1 when it cannot be had (download.c). */
int	tr_srv__export_size(struct tr_req *r, const char *slug, int version,
	    const char *status, const struct tr_export_format *fmt,
	    size_t *size);
void	tr_srv_export(struct tr_req *r, struct tr_resp *resp,
	    const char *slug, int version, const char *format);

/* Load slug@version (0: the latest visible) if r->who may see it, else
 * 404 (also for versions that exist but are not visible: their
 * existence is not told).  flags as tr_db_load_version.  Returns 0, or
 * -1 with resp filled. */
struct tr_version;
/* The one 404 for a product or version that does not exist or that
 * the caller may not see (version 0: the product); HTML routes turn it
 * into a page.  Every such answer is byte-identical, whatever the
 * reason. */
void	tr_srv__not_found(struct tr_resp *resp, const char *slug,
	    int version);
int	tr_srv__load_visible(struct tr_req *r, struct tr_resp *resp,
	    const char *slug, int version, int flags,
	    struct tr_version **out);

/* ---- html.c: the catalog ---- */

void	tr_html_catalog(struct tr_req *r, struct tr_resp *resp);
/* GET /compare?p=SLUG[@N]&p=...: up to TR_APP_COMPARE_MAX versions the
 * caller may see, one T(theta) plot and a table (html.c). */
void	tr_html_compare(struct tr_req *r, struct tr_resp *resp);
void	tr_html_product(struct tr_req *r, struct tr_resp *resp,
	    const char *slug, int version);
void	tr_html_report_file(struct tr_req *r, struct tr_resp *resp,
	    const char *slug, int version, const char *name);
void	tr_html_css(struct tr_req *r, struct tr_resp *resp);
/* An HTML error page (for the catalog's routes). */
void	tr_html_error(struct tr_resp *resp, unsigned status,
	    const char *title, const char *msg);

#endif
