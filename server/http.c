/* http.c - the libmicrohttpd glue: the daemon and its thread pool, the
 * per-thread database slots, request bodies with a hard cap, bearer
 * tokens, routing, security headers, the access log, and stopping on
 * SIGINT/SIGTERM.
 *
 * Threads: MHD's pool runs every handler of a connection in one worker
 * thread.  The first request a worker serves claims a slot (under
 * srv->lock) and opens its own database connection there; the slot
 * stays that thread's until the server stops, so a connection is never
 * used by two threads.  There is no global state: everything hangs off
 * struct tr_server, which MHD passes to every callback. */
#include <arpa/inet.h>
#include <netinet/in.h>
#include <signal.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>

#include <microhttpd.h>

#include "export/export.h"
#include "server/server_int.h"

#define CONN_MEMORY_LIMIT	(128UL << 10)	/* headers and buffers */

void
tr_server_opts_init(struct tr_server_opts *o)
{
	memset(o, 0, sizeof(*o));
	o->addr = "127.0.0.1";
	o->port = 8080;
	o->threads = TR_SERVER_THREADS_DEFAULT;
	o->max_upload = TR_SERVER_UPLOAD_DEFAULT;
	o->timeout_s = TR_SERVER_TIMEOUT_DEFAULT;
	o->announce = stdout;
	o->log = stderr;
}

/* ---- database slots ---------------------------------------------- */

/* This thread's slot, its database connection opened on first use.
 * NULL (err filled) when it cannot be opened or no slot is free. */
static struct tr_slot *
thread_slot(struct tr_server *srv, struct tr_err *err)
{
	pthread_t self = pthread_self();
	struct tr_slot *s = NULL;
	size_t i;

	pthread_mutex_lock(&srv->lock);
	for (i = 0; i < srv->n_slots; i++)
		if (srv->slots[i].used &&
		    pthread_equal(srv->slots[i].owner, self)) {
			s = &srv->slots[i];
			break;
		}
	if (s == NULL)
		for (i = 0; i < srv->n_slots; i++)
			if (!srv->slots[i].used) {
				s = &srv->slots[i];
				s->used = 1;
				s->owner = self;
				break;
			}
	pthread_mutex_unlock(&srv->lock);
	if (s == NULL) {
		tr_err_set(err, TR_ERROR, "no database slot for this thread");
		return NULL;
	}
	/* Only this thread touches s->db from here on. */
	if (s->db == NULL) {
		struct tr_db *db = NULL;

		if (tr_db_open(&db, srv->o.db_uri, 0, err) < 0)
			return NULL;
		if (tr_db_check_schema(db, err) < 0) {
			tr_db_close(db);
			return NULL;
		}
		s->db = db;
	}
	return s;
}

/* ---- request helpers --------------------------------------------- */

const char *
tr_srv__arg(struct tr_req *r, const char *name)
{
	return MHD_lookup_connection_value(r->conn, MHD_GET_ARGUMENT_KIND,
	    name);
}

const char *
tr_srv__header(struct tr_req *r, const char *name)
{
	return MHD_lookup_connection_value(r->conn, MHD_HEADER_KIND, name);
}

int
tr_srv__auth(struct tr_req *r, struct tr_resp *resp)
{
	struct tr_err err = TR_ERR_INIT;
	const char *h = tr_srv__header(r, MHD_HTTP_HEADER_AUTHORIZATION);

	tr_principal_anonymous(&r->who);
	if (h == NULL)
		return 0;
	if (strncmp(h, "Bearer ", 7) != 0) {
		tr_srv__error(resp, 401, "unauthorized", "the Authorization "
		    "header must be 'Bearer TOKEN'");
		return -1;
	}
	h += 7;
	while (*h == ' ')
		h++;
	if (tr_db_token_authenticate(r->db, h, &r->who, &err) < 0) {
		tr_principal_anonymous(&r->who);
		if (err.code == TR_EPERM)
			tr_srv__error(resp, 401, "unauthorized", "%s", err.msg);
		else
			tr_srv__from_err(resp, &err);
		return -1;
	}
	return 0;
}

/* Split r->url into r->seg[] (empty segments dropped).  -1 when there
 * are too many or the path is too long. */
static int
split_path(struct tr_req *r)
{
	char *p, *q;
	size_t n = strlen(r->url);

	if (n >= sizeof(r->path))
		return -1;
	memcpy(r->path, r->url, n + 1);
	r->n_seg = 0;
	for (p = r->path; *p != '\0'; p = q) {
		while (*p == '/')
			*p++ = '\0';
		if (*p == '\0')
			break;
		for (q = p; *q != '\0' && *q != '/'; q++)
			;
		if (r->n_seg == TR_REQ_MAX_SEGS)
			return -1;
		r->seg[r->n_seg++] = p;
	}
	return 0;
}

static int
seg_is(const struct tr_req *r, size_t i, const char *s)
{
	return i < r->n_seg && strcmp(r->seg[i], s) == 0;
}

/* ---- routing ------------------------------------------------------ */

enum { M_GET = 1, M_POST = 2 };

static int
method_ok(struct tr_req *r, struct tr_resp *resp, int allowed)
{
	int m = strcmp(r->method, "GET") == 0 || r->head ? M_GET :
	    strcmp(r->method, "POST") == 0 ? M_POST : 0;

	if (m & allowed)
		return 1;
	resp->allow = allowed == M_POST ? "POST" : "GET, HEAD";
	tr_srv__error(resp, 405, "method_not_allowed", "%s is not allowed "
	    "here; use %s", r->method, resp->allow);
	return 0;
}

static void
route_api(struct tr_req *r, struct tr_resp *resp)
{
	size_t n = r->n_seg;
	int version = 0;

	if (n >= 6 && seg_is(r, 2, "products") && seg_is(r, 4, "versions") &&
	    (version = tr_srv__parse_version(r->seg[5])) < 0) {
		tr_srv__error(resp, 404, "not_found", "'%.40s' is not a version "
		    "number", r->seg[5]);
		return;
	}
	if (n == 3 && seg_is(r, 2, "health")) {
		if (method_ok(r, resp, M_GET))
			tr_api_health(r, resp);
	} else if (n == 3 && seg_is(r, 2, "products")) {
		if (method_ok(r, resp, M_GET))
			tr_api_products(r, resp);
	} else if (n == 3 && seg_is(r, 2, "keys")) {
		if (method_ok(r, resp, M_GET))
			tr_api_keys(r, resp);
	} else if (n == 3 && seg_is(r, 2, "submissions")) {
		if (method_ok(r, resp, M_POST))
			tr_api_submit(r, resp);
	} else if (n == 4 && seg_is(r, 2, "products")) {
		if (method_ok(r, resp, M_GET))
			tr_api_product(r, resp, r->seg[3]);
	} else if (n == 6 && seg_is(r, 2, "products") &&
	    seg_is(r, 4, "versions")) {
		if (method_ok(r, resp, M_GET))
			tr_api_version(r, resp, r->seg[3], version);
	} else if (n == 7 && seg_is(r, 2, "products") &&
	    seg_is(r, 4, "versions") && seg_is(r, 6, "review")) {
		if (method_ok(r, resp, M_POST))
			tr_api_review(r, resp, r->seg[3], version);
	} else if (n == 8 && seg_is(r, 2, "products") &&
	    seg_is(r, 4, "versions") && seg_is(r, 6, "exports")) {
		if (method_ok(r, resp, M_GET))
			tr_srv_export(r, resp, r->seg[3], version, r->seg[7]);
	} else
		tr_srv__error(resp, 404, "not_found", "no such route");
}

static void
route_html(struct tr_req *r, struct tr_resp *resp)
{
	size_t n = r->n_seg;
	int version = 0;

	if (!method_ok(r, resp, M_GET))
		return;
	if (n >= 4 && seg_is(r, 0, "products") && seg_is(r, 2, "versions") &&
	    (version = tr_srv__parse_version(r->seg[3])) < 0) {
		tr_html_error(resp, 404, "Not found", "No such version.");
		return;
	}
	if (n == 0)
		tr_html_catalog(r, resp);
	else if (n == 2 && seg_is(r, 0, "static") && seg_is(r, 1, "style.css"))
		tr_html_css(r, resp);
	else if (n == 2 && seg_is(r, 0, "products"))
		tr_html_product(r, resp, r->seg[1], 0);
	else if (n == 4 && seg_is(r, 0, "products") && seg_is(r, 2, "versions"))
		tr_html_product(r, resp, r->seg[1], version);
	else if (n == 6 && seg_is(r, 0, "products") &&
	    seg_is(r, 2, "versions") && seg_is(r, 4, "report"))
		tr_html_report_file(r, resp, r->seg[1], version, r->seg[5]);
	else
		tr_html_error(resp, 404, "Not found", "No such page.");
}

static void
route(struct tr_req *r, struct tr_resp *resp)
{
	struct tr_err err = TR_ERR_INIT;
	int api;

	if (split_path(r) < 0) {
		tr_srv__error(resp, 404, "not_found", "no such route");
		return;
	}
	api = seg_is(r, 0, "api") && seg_is(r, 1, "v1");
	if (r->too_big) {
		tr_srv__error(resp, 413, "payload_too_large", "the request body "
		    "is larger than %zu bytes", r->body_cap);
		return;
	}
	if ((r->slot = thread_slot(r->srv, &err)) == NULL) {
		tr_srv__from_err(resp, &err);
		return;
	}
	r->db = r->slot->db;
	if (tr_srv__auth(r, resp) < 0) {
		if (!api)
			tr_html_error(resp, resp->status, "Unauthorized", "The "
			    "token sent with the request is not valid.");
		return;
	}
	if (api)
		route_api(r, resp);
	else
		route_html(r, resp);
	/* After an internal error, a connection that no longer answers
	 * (a PostgreSQL server restarted) is dropped, so that this
	 * thread's next request opens a new one. */
	if (resp->status >= 500 && tr_db_check_schema(r->slot->db, &err) < 0) {
		tr_db_close(r->slot->db);
		r->slot->db = NULL;
	}
}

/* ---- sending ------------------------------------------------------ */

/* Write s to fp with control characters as '?', so that a request
 * cannot forge log lines. */
static void
log_clean(FILE *fp, const char *s, size_t max)
{
	size_t i;

	for (i = 0; s[i] != '\0' && i < max; i++)
		fputc((unsigned char)s[i] < 0x20 || s[i] == 0x7f ? '?' : s[i],
		    fp);
}

static void
access_log(struct tr_req *r, const struct tr_resp *resp)
{
	const union MHD_ConnectionInfo *ci;
	char addr[INET6_ADDRSTRLEN] = "-";
	FILE *fp = r->srv->o.log;

	if (fp == NULL)
		return;
	ci = MHD_get_connection_info(r->conn,
	    MHD_CONNECTION_INFO_CLIENT_ADDRESS);
	if (ci != NULL && ci->client_addr != NULL) {
		const struct sockaddr *sa = ci->client_addr;

		if (sa->sa_family == AF_INET)
			inet_ntop(AF_INET, &((const struct sockaddr_in *)
			    (const void *)sa)->sin_addr, addr, sizeof(addr));
		else if (sa->sa_family == AF_INET6)
			inet_ntop(AF_INET6, &((const struct sockaddr_in6 *)
			    (const void *)sa)->sin6_addr, addr, sizeof(addr));
	}
	flockfile(fp);
	fprintf(fp, "%s \"", addr);
	log_clean(fp, r->method, 16);
	fputc(' ', fp);
	log_clean(fp, r->url, 300);
	fprintf(fp, "\" %u %zu %s\n", resp->status, resp->len,
	    r->who.label[0] ? r->who.label : "-");
	funlockfile(fp);
	fflush(fp);
}

static enum MHD_Result
send_resp(struct tr_req *r, struct tr_resp *resp)
{
	struct MHD_Response *mr;
	enum MHD_Result ret;

	if (resp->status == 0)
		tr_srv__error(resp, 500, "internal", "no answer");
	if (resp->status == 304) {
		free(resp->data);
		resp->data = NULL;
		resp->len = 0;
	}
	mr = MHD_create_response_from_buffer(resp->len, resp->data,
	    resp->data ? MHD_RESPMEM_MUST_FREE : MHD_RESPMEM_PERSISTENT);
	if (mr == NULL) {
		free(resp->data);
		return MHD_NO;
	}
	resp->data = NULL;		/* MHD frees it now */
	if (resp->ctype != NULL && resp->status != 304)
		MHD_add_response_header(mr, MHD_HTTP_HEADER_CONTENT_TYPE,
		    resp->ctype);
	MHD_add_response_header(mr, "Content-Security-Policy",
	    "default-src 'none'; img-src 'self'; style-src 'self'");
	MHD_add_response_header(mr, "X-Content-Type-Options", "nosniff");
	MHD_add_response_header(mr, "Referrer-Policy", "no-referrer");
	MHD_add_response_header(mr, "X-Frame-Options", "DENY");
	if (resp->etag[0])
		MHD_add_response_header(mr, MHD_HTTP_HEADER_ETAG, resp->etag);
	if (resp->location[0])
		MHD_add_response_header(mr, MHD_HTTP_HEADER_LOCATION,
		    resp->location);
	if (resp->disposition[0])
		MHD_add_response_header(mr, "Content-Disposition",
		    resp->disposition);
	if (resp->allow != NULL)
		MHD_add_response_header(mr, MHD_HTTP_HEADER_ALLOW, resp->allow);
	if (resp->www_auth)
		MHD_add_response_header(mr, MHD_HTTP_HEADER_WWW_AUTHENTICATE,
		    "Bearer realm=\"transreg\"");
	MHD_add_response_header(mr, MHD_HTTP_HEADER_CACHE_CONTROL,
	    resp->cache ? resp->cache : "no-cache");
	ret = MHD_queue_response(r->conn, resp->status, mr);
	access_log(r, resp);
	MHD_destroy_response(mr);
	return ret;
}

/* ---- the MHD callbacks -------------------------------------------- */

static size_t
body_cap(const struct tr_server *srv, const char *url)
{
	static const char sub[] = "/api/v1/submissions";
	size_t n = sizeof(sub) - 1;

	/* That route, also spelled with a trailing slash. */
	return strncmp(url, sub, n) == 0 && (url[n] == '\0' || (url[n] == '/' &&
	    url[n + 1] == '\0')) ? srv->o.max_upload :
	    TR_SERVER_JSON_BODY_MAX;
}

/* Content-Length above the cap, or unparsable: 1. */
static int
declared_too_big(struct MHD_Connection *c, size_t cap)
{
	const char *h = MHD_lookup_connection_value(c, MHD_HEADER_KIND,
	    MHD_HTTP_HEADER_CONTENT_LENGTH);
	uint64_t v = 0;
	size_t i;

	if (h == NULL)
		return 0;
	for (i = 0; h[i] >= '0' && h[i] <= '9'; i++) {
		if (v > (UINT64_MAX - 9) / 10)
			return 1;
		v = v * 10 + (uint64_t)(h[i] - '0');
	}
	return v > cap;
}

static enum MHD_Result
on_request(void *cls, struct MHD_Connection *conn, const char *url,
    const char *method, const char *version, const char *upload_data,
    size_t *upload_data_size, void **con_cls)
{
	struct tr_server *srv = cls;
	struct tr_req *r = *con_cls;
	struct tr_resp resp;
	struct tr_err err = TR_ERR_INIT;
	enum MHD_Result ret;

	(void)version;
	if (r == NULL) {
		if ((r = calloc(1, sizeof(*r))) == NULL)
			return MHD_NO;
		r->srv = srv;
		r->conn = conn;
		r->method = method;
		r->url = url;
		r->head = strcmp(method, "HEAD") == 0;
		r->body_cap = body_cap(srv, url);
		tr_buf_init(&r->body, r->body_cap);
		tr_principal_anonymous(&r->who);
		*con_cls = r;
		if (declared_too_big(conn, r->body_cap)) {
			/* Refuse before reading any of it; MHD closes the
			 * connection after this answer. */
			memset(&resp, 0, sizeof(resp));
			r->too_big = 1;
			tr_srv__error(&resp, 413, "payload_too_large", "the "
			    "request body is larger than %zu bytes",
			    r->body_cap);
			r->started = 2;
			return send_resp(r, &resp);
		}
		return MHD_YES;
	}
	if (r->started == 2) {			/* answered already */
		*upload_data_size = 0;
		return MHD_YES;
	}
	if (*upload_data_size > 0) {
		if (!r->too_big && tr_buf_add(&r->body, upload_data,
		    *upload_data_size, &err) < 0) {
			r->too_big = 1;		/* keep reading, discard */
			tr_buf_release(&r->body);
		}
		*upload_data_size = 0;
		return MHD_YES;
	}
	memset(&resp, 0, sizeof(resp));
	route(r, &resp);
	r->started = 2;
	ret = send_resp(r, &resp);
	return ret;
}

static void
on_completed(void *cls, struct MHD_Connection *conn, void **con_cls,
    enum MHD_RequestTerminationCode toe)
{
	struct tr_req *r = *con_cls;

	(void)cls;
	(void)conn;
	(void)toe;
	if (r == NULL)
		return;
	tr_buf_release(&r->body);
	free(r);
	*con_cls = NULL;
}

/* ---- running ------------------------------------------------------ */

static int
check_opts(const struct tr_server_opts *o, struct tr_err *err)
{
	if (o->db_uri == NULL)
		return tr_err_set(err, TR_EUSAGE, "no registry given");
	if (o->threads < 1 || o->threads > TR_SERVER_THREADS_MAX)
		return tr_err_set(err, TR_EUSAGE, "threads must be within "
		    "1..%d", TR_SERVER_THREADS_MAX);
	if (o->port > 65535)
		return tr_err_set(err, TR_EUSAGE, "port %u is not within "
		    "0..65535", o->port);
	if (o->max_upload < 1024 || o->max_upload > TR_SERVER_UPLOAD_MAX)
		return tr_err_set(err, TR_EUSAGE, "the upload cap must be "
		    "within 1024..%lu bytes", TR_SERVER_UPLOAD_MAX);
	if (o->timeout_s < 1 || o->timeout_s > 3600)
		return tr_err_set(err, TR_EUSAGE, "the timeout must be within "
		    "1..3600 seconds");
	return 0;
}

static void
close_slots(struct tr_server *srv)
{
	size_t i;

	for (i = 0; i < srv->n_slots; i++) {
		tr_db_close(srv->slots[i].db);
		if (srv->slots[i].rep != NULL)
			tr_export_out_release(srv->slots[i].rep);
		free(srv->slots[i].rep);
		free(srv->slots[i].rep_maps);
		tr_bcache_release(&srv->slots[i].exp);
	}
	free(srv->slots);
	srv->slots = NULL;
}

int
tr_server_run(const struct tr_server_opts *o, struct tr_err *err)
{
	struct tr_server srv;
	struct MHD_Daemon *d = NULL;
	struct sockaddr_in sin;
	struct sockaddr_in6 sin6;
	struct sockaddr *sa;
	const union MHD_DaemonInfo *di;
	struct tr_db *db = NULL;
	sigset_t set;
	unsigned flags = MHD_USE_INTERNAL_POLLING_THREAD | MHD_USE_ERROR_LOG |
	    MHD_USE_AUTO;
	size_t i;
	int rc, sig, v6 = 0;

	if ((rc = check_opts(o, err)) < 0)
		return rc;
	memset(&sin, 0, sizeof(sin));
	memset(&sin6, 0, sizeof(sin6));
	if (inet_pton(AF_INET, o->addr, &sin.sin_addr) == 1) {
		sin.sin_family = AF_INET;
		sin.sin_port = htons((uint16_t)o->port);
		sa = (struct sockaddr *)&sin;
	} else if (inet_pton(AF_INET6, o->addr, &sin6.sin6_addr) == 1) {
		sin6.sin6_family = AF_INET6;
		sin6.sin6_port = htons((uint16_t)o->port);
		sa = (struct sockaddr *)&sin6;
		flags |= MHD_USE_IPv6;
		v6 = 1;
	} else
		return tr_err_set(err, TR_EUSAGE, "'%s' is not a numeric IPv4 "
		    "or IPv6 address", o->addr);

	/* The registry must open and be current before anything listens. */
	if ((rc = tr_db_open(&db, o->db_uri, 0, err)) < 0)
		return rc;
	rc = tr_db_check_schema(db, err);
	tr_db_close(db);
	if (rc < 0)
		return rc;

	memset(&srv, 0, sizeof(srv));
	srv.o = *o;
	srv.n_slots = o->threads;
	if ((srv.slots = calloc(srv.n_slots, sizeof(*srv.slots))) == NULL)
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	for (i = 0; i < srv.n_slots; i++)
		tr_bcache_init(&srv.slots[i].exp, TR_SRV_EXP_CACHE_ENTRIES,
		    TR_SRV_EXP_CACHE_BYTES);
	pthread_mutex_init(&srv.lock, NULL);

	/* The workers inherit this mask: only this thread takes the
	 * signals, in sigwait below. */
	sigemptyset(&set);
	sigaddset(&set, SIGINT);
	sigaddset(&set, SIGTERM);
	sigaddset(&set, SIGPIPE);
	pthread_sigmask(SIG_BLOCK, &set, NULL);

	d = MHD_start_daemon(flags, 0, NULL, NULL, on_request, &srv,
	    MHD_OPTION_SOCK_ADDR, sa,
	    MHD_OPTION_THREAD_POOL_SIZE, (unsigned)(o->threads > 1 ?
	    o->threads : 0),
	    MHD_OPTION_CONNECTION_TIMEOUT, o->timeout_s,
	    MHD_OPTION_CONNECTION_MEMORY_LIMIT, (size_t)CONN_MEMORY_LIMIT,
	    MHD_OPTION_CONNECTION_LIMIT, (unsigned)TR_SERVER_CONNECTIONS_MAX,
	    MHD_OPTION_NOTIFY_COMPLETED, on_completed, &srv,
	    MHD_OPTION_END);
	if (d == NULL) {
		rc = tr_err_set(err, TR_EIO, "cannot listen on %s%s%s:%u",
		    v6 ? "[" : "", o->addr, v6 ? "]" : "", o->port);
		goto done;
	}
	di = MHD_get_daemon_info(d, MHD_DAEMON_INFO_BIND_PORT);
	if (o->announce != NULL) {
		fprintf(o->announce, "listening on http://%s%s%s:%u/\n",
		    v6 ? "[" : "", o->addr, v6 ? "]" : "",
		    di ? (unsigned)di->port : o->port);
		fflush(o->announce);
	}
	for (;;) {
		if (sigwait(&set, &sig) != 0)
			continue;
		if (sig == SIGINT || sig == SIGTERM)
			break;
	}
	if (o->log != NULL) {
		fprintf(o->log, "transreg: stopping (%s)\n", sig == SIGINT ?
		    "SIGINT" : "SIGTERM");
		fflush(o->log);
	}
	MHD_stop_daemon(d);
	rc = 0;
done:
	close_slots(&srv);
	pthread_mutex_destroy(&srv.lock);
	return rc;
}
