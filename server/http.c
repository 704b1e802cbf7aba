/* http.c - the libmicrohttpd glue: the daemon and its thread pool, the
 * per-thread database slots, request heads checked (size, token, role)
 * before any body is read, bodies with a hard cap (submissions streamed
 * to a temporary file), bearer tokens, routing, security headers (also
 * on libmicrohttpd's own error answers), the access log, the deadlines
 * for request heads and bodies with a reserve of connections, and
 * stopping on SIGINT/SIGTERM.
 *
 * Threads: MHD's pool runs every handler of a connection in one worker
 * thread.  The first request a worker serves claims a slot (under
 * srv->lock) and opens its own database connection there; the slot
 * stays that thread's until the server stops, so a connection is never
 * used by two threads.  There is no global state: everything hangs off
 * struct tr_server, which MHD passes to every callback. */
#define _GNU_SOURCE		/* RTLD_NEXT */
#include <arpa/inet.h>
#include <dlfcn.h>
#include <errno.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <signal.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <microhttpd.h>

#include "export/export.h"
#include "server/server_int.h"

/* Headers and buffers of a connection.  libmicrohttpd clears its pool
 * between the requests of a keep-alive connection, so the size is paid
 * on every request (a memset of 128 KiB was 8 % of a cached download:
 * docs/performance.md); 32 KiB is libmicrohttpd's own default. */
#define CONN_MEMORY_LIMIT	(32UL << 10)

void
tr_server_opts_init(struct tr_server_opts *o)
{
	memset(o, 0, sizeof(*o));
	o->addr = "127.0.0.1";
	o->port = 8080;
	o->threads = TR_SERVER_THREADS_DEFAULT;
	o->max_upload = TR_SERVER_UPLOAD_DEFAULT;
	o->timeout_s = TR_SERVER_TIMEOUT_DEFAULT;
	o->per_address = TR_SERVER_PER_ADDRESS_DEFAULT;
	o->head_timeout_s = TR_SERVER_HEAD_TIMEOUT_DEFAULT;
	o->body_timeout_s = TR_SERVER_BODY_TIMEOUT_DEFAULT;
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

struct args_acc {
	const char	 *name;
	const char	**vals;
	size_t		  max, n;
};

static enum MHD_Result
args_one(void *cls, enum MHD_ValueKind kind, const char *key,
    const char *value)
{
	struct args_acc *a = cls;

	(void)kind;
	if (key != NULL && strcmp(key, a->name) == 0) {
		if (a->n < a->max)
			a->vals[a->n] = value ? value : "";
		a->n++;
	}
	return MHD_YES;
}

size_t
tr_srv__args(struct tr_req *r, const char *name, const char **vals,
    size_t max)
{
	struct args_acc a;

	a.name = name;
	a.vals = vals;
	a.max = max;
	a.n = 0;
	MHD_get_connection_values(r->conn, MHD_GET_ARGUMENT_KIND, args_one,
	    &a);
	return a.n;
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
	if ((h = tr_srv__bearer(h)) == NULL) {
		tr_srv__error(resp, 401, "unauthorized", "the Authorization "
		    "header must be 'Bearer TOKEN'");
		return -1;
	}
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
	} else if (n == 7 && seg_is(r, 2, "products") &&
	    seg_is(r, 4, "versions") && (seg_is(r, 6, "release") ||
	    seg_is(r, 6, "release.minisig"))) {
		if (method_ok(r, resp, M_GET))
			tr_api_release(r, resp, r->seg[3], version,
			    seg_is(r, 6, "release.minisig"));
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
	else if (n == 1 && seg_is(r, 0, "compare"))
		tr_html_compare(r, resp);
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

/* What the request head alone decides, before any body is read: the
 * path, the declared size, the token and, for the routes that take a
 * body, who may send one.  Returns 0, or -1 with resp filled. */
static int
check_head(struct tr_req *r, struct tr_resp *resp)
{
	struct tr_server *srv = r->srv;
	struct tr_err err = TR_ERR_INIT;
	const char *cl = tr_srv__header(r, MHD_HTTP_HEADER_CONTENT_LENGTH);
	unsigned long long declared = 0, want;
	int api;

	if (tr_srv__split_path(r->url, r->path, r->seg, &r->n_seg) < 0) {
		tr_srv__error(resp, 404, "not_found", "no such route");
		return -1;
	}
	api = seg_is(r, 0, "api") && seg_is(r, 1, "v1");
	r->kind = tr_srv__route_kind(r->method, r->seg, r->n_seg);
	r->body_cap = r->kind == TR_ROUTE_SUBMIT ? srv->o.max_upload :
	    TR_SERVER_JSON_BODY_MAX;
	if (cl != NULL && (tr_srv__content_length(cl, &declared) < 0 ||
	    declared > r->body_cap)) {
		/* Refused before any of it is read; MHD closes the
		 * connection after this answer. */
		r->too_big = 1;
		tr_srv__error(resp, 413, "payload_too_large", "the request body "
		    "is larger than %zu bytes", r->body_cap);
		return -1;
	}
	if ((r->slot = thread_slot(srv, &err)) == NULL) {
		tr_srv__from_err(resp, &err);
		return -1;
	}
	r->db = r->slot->db;
	if (tr_srv__auth(r, resp) < 0) {
		if (!api)
			tr_html_error(resp, resp->status, "Unauthorized", "The "
			    "token sent with the request is not valid.");
		return -1;
	}
	if (r->kind == TR_ROUTE_REVIEW)
		return tr_api_need_token(r, resp);
	if (r->kind != TR_ROUTE_SUBMIT)
		return 0;
	if (tr_api_submit_head(r, resp) < 0)
		return -1;
	/* Its share of the uploads in flight: what it declares, or the
	 * cap for a chunked body. */
	want = cl != NULL ? declared : srv->o.max_upload;
	pthread_mutex_lock(&srv->conn_lock);
	if (srv->upload_reserved + want <= (unsigned long long)
	    TR_SERVER_UPLOADS_IN_FLIGHT * srv->o.max_upload) {
		srv->upload_reserved += want;
		r->reserved = want;
		want = 0;
	}
	pthread_mutex_unlock(&srv->conn_lock);
	if (want > 0) {
		tr_srv__error(resp, 503, "busy", "too many uploads in progress; "
		    "try again later");
		return -1;
	}
	return 0;
}

static void
route(struct tr_req *r, struct tr_resp *resp)
{
	struct tr_err err = TR_ERR_INIT;
	int api = seg_is(r, 0, "api") && seg_is(r, 1, "v1");

	if (r->too_big) {
		tr_srv__error(resp, 413, "payload_too_large", "the request body "
		    "is larger than %zu bytes", r->body_cap);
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

static void
access_log(struct tr_req *r, const struct tr_resp *resp)
{
	const union MHD_ConnectionInfo *ci;
	char addr[INET6_ADDRSTRLEN] = "-";
	char method[40], url[610], label[210];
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
	/* Control characters as '?', '"' and '\\' escaped: a request
	 * can neither forge a line nor end the quoted field. */
	tr_srv__log_escape(method, sizeof(method), r->method, 16);
	tr_srv__log_escape(url, sizeof(url), r->url, 300);
	tr_srv__log_escape(label, sizeof(label), r->who.label[0] ?
	    r->who.label : "-", 100);
	flockfile(fp);
	fprintf(fp, "%s \"%s %s\" %u %zu %s\n", addr, method, url,
	    resp->status, resp->len, label);
	funlockfile(fp);
	fflush(fp);
}

#define CSP	"default-src 'none'; img-src 'self'; style-src 'self'"

static void
add_security_headers(struct MHD_Response *mr)
{
	MHD_add_response_header(mr, "Content-Security-Policy", CSP);
	MHD_add_response_header(mr, "X-Content-Type-Options", "nosniff");
	MHD_add_response_header(mr, "Referrer-Policy", "no-referrer");
	MHD_add_response_header(mr, "X-Frame-Options", "DENY");
}

/* libmicrohttpd answers some bad requests itself, before any handler
 * runs (400 a malformed head, 413 an unreadable Content-Length, 414 a
 * request line, 431 headers above the connection's memory), and has no
 * hook for those answers.  It queues them through its public
 * MHD_queue_response, called through its PLT, so this definition in the
 * program is the one it calls: it gives a response without the
 * security headers those of the application's answers, then hands it
 * to the library's own function (the next definition, dlsym
 * RTLD_NEXT).  The application's answers already have them and pass
 * unchanged. */
enum MHD_Result
MHD_queue_response(struct MHD_Connection *connection,
    unsigned int status_code, struct MHD_Response *response)
{
	enum MHD_Result (*next)(struct MHD_Connection *, unsigned int,
	    struct MHD_Response *);
	void *sym = dlsym(RTLD_NEXT, "MHD_queue_response");

	if (sym == NULL)
		return MHD_NO;
	memcpy(&next, &sym, sizeof(next));
	if (response != NULL && MHD_get_response_header(response,
	    "Content-Security-Policy") == NULL)
		add_security_headers(response);
	return next(connection, status_code, response);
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
	add_security_headers(mr);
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

static double
now_s(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + (double)ts.tv_nsec / 1e9;
}

/* The request on c is now in phase ph (TR_PH_*), from now on. */
static void
set_phase(struct tr_server *srv, struct tr_conn *c, int ph)
{
	if (c == NULL)
		return;
	pthread_mutex_lock(&srv->conn_lock);
	c->phase = ph;
	c->since = now_s();
	pthread_mutex_unlock(&srv->conn_lock);
}

/* Shut c's socket down (both ways; the fd stays libmicrohttpd's, which
 * then sees the end of the stream and closes the connection).  Called
 * under srv->conn_lock, so c is still open: it leaves the list, in
 * on_connection, under the same lock, before libmicrohttpd closes its
 * socket. */
static void
cut(struct tr_conn *c)
{
	if (c->fd >= 0 && !c->cut)
		shutdown(c->fd, SHUT_RDWR);
	c->cut = 1;
}

static void
on_connection(void *cls, struct MHD_Connection *conn, void **socket_context,
    enum MHD_ConnectionNotificationCode toe)
{
	struct tr_server *srv = cls;
	struct tr_conn *c = *socket_context, *o;
	const union MHD_ConnectionInfo *ci;

	if (toe == MHD_CONNECTION_NOTIFY_CLOSED) {
		if (c == NULL)
			return;
		pthread_mutex_lock(&srv->conn_lock);
		if (c->prev != NULL)
			c->prev->next = c->next;
		else
			srv->conn_head = c->next;
		if (c->next != NULL)
			c->next->prev = c->prev;
		else
			srv->conn_tail = c->prev;
		srv->n_conns--;
		pthread_mutex_unlock(&srv->conn_lock);
		free(c);
		*socket_context = NULL;
		return;
	}
	/* Untracked if out of memory: no deadline but --timeout. */
	if ((c = calloc(1, sizeof(*c))) == NULL)
		return;
	ci = MHD_get_connection_info(conn, MHD_CONNECTION_INFO_CONNECTION_FD);
	c->fd = ci != NULL ? (int)ci->connect_fd : -1;
	c->phase = TR_PH_HEAD;
	c->since = now_s();
	pthread_mutex_lock(&srv->conn_lock);
	c->prev = srv->conn_tail;
	if (srv->conn_tail != NULL)
		srv->conn_tail->next = c;
	else
		srv->conn_head = c;
	srv->conn_tail = c;
	srv->n_conns++;
	/* The reserve: past CONNECTIONS_MAX - RESERVE open connections, the
	 * oldest one still sending its request head gives way. */
	if (srv->n_conns > TR_SERVER_CONNECTIONS_MAX - TR_SERVER_RESERVE)
		for (o = srv->conn_head; o != NULL && o != c; o = o->next)
			if (o->phase == TR_PH_HEAD && !o->cut) {
				cut(o);
				break;
			}
	pthread_mutex_unlock(&srv->conn_lock);
	*socket_context = c;
}

/* Cut every connection past its deadline: the whole request head
 * within --head-timeout (from the connection's start, or the end of
 * its previous request), the whole body within --body-timeout. */
static void
sweep(struct tr_server *srv)
{
	double t = now_s();
	struct tr_conn *c;
	unsigned heads = 0, bodies = 0;

	pthread_mutex_lock(&srv->conn_lock);
	for (c = srv->conn_head; c != NULL; c = c->next) {
		if (c->cut)
			continue;
		if (c->phase == TR_PH_HEAD &&
		    t - c->since >= srv->o.head_timeout_s) {
			cut(c);
			heads++;
		} else if (c->phase == TR_PH_BODY &&
		    t - c->since >= srv->o.body_timeout_s) {
			cut(c);
			bodies++;
		}
	}
	pthread_mutex_unlock(&srv->conn_lock);
	if (bodies > 0 && srv->o.log != NULL) {
		fprintf(srv->o.log, "transreg: closed %u connection%s: request "
		    "body not complete in %u s\n", bodies, bodies > 1 ? "s" : "",
		    srv->o.body_timeout_s);
		fflush(srv->o.log);
	}
	(void)heads;		/* idle keep-alive connections, mostly */
}

/* Append n bytes of a submission's body to its temporary file, made
 * (and unlinked at once: nothing is left behind, whatever happens) on
 * the first bytes. */
static void
body_to_file(struct tr_req *r, const char *data, size_t n)
{
	const char *tmp = getenv("TMPDIR");
	char path[512];
	ssize_t w;

	if (r->body_err)
		return;
	if (r->body_n + n > r->body_cap) {
		r->too_big = 1;		/* keep reading, discard */
		if (r->body_fd >= 0)
			close(r->body_fd);
		r->body_fd = -1;
		return;
	}
	if (r->body_fd < 0) {
		int k = snprintf(path, sizeof(path), "%s/transreg-body-XXXXXX",
		    tmp && tmp[0] ? tmp : "/tmp");

		if (k < 0 || (size_t)k >= sizeof(path) ||
		    (r->body_fd = mkstemp(path)) < 0) {
			r->body_err = 1;
			return;
		}
		unlink(path);
	}
	while (n > 0) {
		if ((w = write(r->body_fd, data, n)) < 0) {
			if (errno == EINTR)
				continue;
			r->body_err = 1;
			close(r->body_fd);
			r->body_fd = -1;
			return;
		}
		data += w;
		n -= (size_t)w;
		r->body_n += (unsigned long long)w;
	}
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
	const union MHD_ConnectionInfo *ci;

	(void)version;
	if (r == NULL) {
		/* The head is complete: the body phase begins, and the head
		 * alone may be answered now, before any body is read. */
		if ((r = calloc(1, sizeof(*r))) == NULL)
			return MHD_NO;
		r->srv = srv;
		r->conn = conn;
		r->method = method;
		r->url = url;
		r->head = strcmp(method, "HEAD") == 0;
		r->body_fd = -1;
		ci = MHD_get_connection_info(conn,
		    MHD_CONNECTION_INFO_SOCKET_CONTEXT);
		r->tc = ci != NULL ? ci->socket_context : NULL;
		tr_principal_anonymous(&r->who);
		*con_cls = r;
		set_phase(srv, r->tc, TR_PH_BODY);
		memset(&resp, 0, sizeof(resp));
		if (check_head(r, &resp) < 0) {
			r->started = 2;
			set_phase(srv, r->tc, TR_PH_ANSWER);
			return send_resp(r, &resp);
		}
		tr_buf_init(&r->body, r->body_cap);
		return MHD_YES;
	}
	if (r->started == 2) {			/* answered already */
		*upload_data_size = 0;
		return MHD_YES;
	}
	if (*upload_data_size > 0) {
		if (r->too_big)
			;
		else if (r->kind == TR_ROUTE_SUBMIT)
			body_to_file(r, upload_data, *upload_data_size);
		else if (tr_buf_add(&r->body, upload_data, *upload_data_size,
		    &err) < 0) {
			r->too_big = 1;		/* keep reading, discard */
			tr_buf_release(&r->body);
		}
		*upload_data_size = 0;
		return MHD_YES;
	}
	/* The whole body is in: what follows has no deadline. */
	set_phase(srv, r->tc, TR_PH_ANSWER);
	memset(&resp, 0, sizeof(resp));
	route(r, &resp);
	r->started = 2;
	return send_resp(r, &resp);
}

static void
on_completed(void *cls, struct MHD_Connection *conn, void **con_cls,
    enum MHD_RequestTerminationCode toe)
{
	struct tr_server *srv = cls;
	struct tr_req *r = *con_cls;

	(void)conn;
	(void)toe;
	if (r == NULL)
		return;
	if (r->reserved > 0) {
		pthread_mutex_lock(&srv->conn_lock);
		srv->upload_reserved -= r->reserved;
		pthread_mutex_unlock(&srv->conn_lock);
	}
	/* A keep-alive connection waits for its next request head. */
	set_phase(srv, r->tc, TR_PH_HEAD);
	if (r->body_fd >= 0)
		close(r->body_fd);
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
	if (o->per_address < 1 || o->per_address > TR_SERVER_CONNECTIONS_MAX)
		return tr_err_set(err, TR_EUSAGE, "connections per address must "
		    "be within 1..%d", TR_SERVER_CONNECTIONS_MAX);
	if (o->head_timeout_s < 1 || o->head_timeout_s >
	    TR_SERVER_DEADLINE_MAX || o->body_timeout_s < 1 ||
	    o->body_timeout_s > TR_SERVER_DEADLINE_MAX)
		return tr_err_set(err, TR_EUSAGE, "the head and body deadlines "
		    "must be within 1..%d seconds", TR_SERVER_DEADLINE_MAX);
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
		tr_app_key_memo_release(&srv->slots[i].exp_memo);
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
	for (i = 0; i < srv.n_slots; i++) {
		tr_bcache_init(&srv.slots[i].exp, TR_SRV_EXP_CACHE_ENTRIES,
		    TR_SRV_EXP_CACHE_BYTES);
		tr_app_key_memo_init(&srv.slots[i].exp_memo);
	}
	pthread_mutex_init(&srv.lock, NULL);
	pthread_mutex_init(&srv.conn_lock, NULL);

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
	    MHD_OPTION_PER_IP_CONNECTION_LIMIT, o->per_address,
	    MHD_OPTION_NOTIFY_COMPLETED, on_completed, &srv,
	    MHD_OPTION_NOTIFY_CONNECTION, on_connection, &srv,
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
	/* Signals, and four times a second the deadlines. */
	for (;;) {
		struct timespec tick = { 0, 250000000L };

		sig = sigtimedwait(&set, NULL, &tick);
		if (sig == SIGINT || sig == SIGTERM)
			break;
		sweep(&srv);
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
	pthread_mutex_destroy(&srv.conn_lock);
	return rc;
}
