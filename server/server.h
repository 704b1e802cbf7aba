/* server.h - the registry server (transreg serve): a JSON API under
 * /api/v1/ and a server-rendered HTML catalog, over libmicrohttpd with a
 * pool of worker threads, each with its own database connection.
 * docs/server.md describes the routes, errors and limits. */
#ifndef TR_SERVER_SERVER_H
#define TR_SERVER_SERVER_H

#include <stddef.h>
#include <stdio.h>

#include "common/err.h"

struct tr_sign_key;

#define TR_SERVER_THREADS_DEFAULT	4
#define TR_SERVER_THREADS_MAX		64
#define TR_SERVER_UPLOAD_DEFAULT	(64UL << 20)	/* bytes */
#define TR_SERVER_UPLOAD_MAX		(1UL << 30)
#define TR_SERVER_JSON_BODY_MAX		(64UL << 10)	/* review bodies */
#define TR_SERVER_TIMEOUT_DEFAULT	30		/* seconds idle */
#define TR_SERVER_CONNECTIONS_MAX	256
/* Connections from one client address at once (--per-address). */
#define TR_SERVER_PER_ADDRESS_DEFAULT	32
/* Deadlines for a whole request head, and for a whole request body
 * (--head-timeout, --body-timeout), in seconds, however busy the
 * client: a client trickling bytes is never idle for --timeout. */
#define TR_SERVER_HEAD_TIMEOUT_DEFAULT	10
#define TR_SERVER_BODY_TIMEOUT_DEFAULT	300
#define TR_SERVER_DEADLINE_MAX		3600
/* The reserve: once more than CONNECTIONS_MAX - RESERVE connections are
 * open, each new one closes the oldest connection still sending its
 * request head, so that requests that send their heads at once (health,
 * reads) are always answered. */
#define TR_SERVER_RESERVE		16
/* Submission bodies being received are streamed to unlinked temporary
 * files in $TMPDIR, at most this many times --max-upload bytes of them
 * at once (more: 503 busy); other bodies (64 KiB at most) in memory. */
#define TR_SERVER_UPLOADS_IN_FLIGHT	4

struct tr_server_opts {
	const char	*addr;		/* numeric IPv4, or IPv6 ("::1") */
	unsigned	 port;		/* 0: any free port */
	unsigned	 threads;	/* worker threads = db connections */
	const char	*db_uri;	/* the registry, as tr_db_open takes */
	size_t		 max_upload;	/* bytes of a request body */
	unsigned	 timeout_s;	/* a connection idle this long is closed */
	unsigned	 per_address;	/* connections from one address */
	unsigned	 head_timeout_s; /* a whole request head */
	unsigned	 body_timeout_s; /* a whole request body */
	FILE		*announce;	/* "listening on http://ADDR:PORT/" */
	FILE		*log;		/* access log lines; NULL: none */
	const struct tr_sign_key *key;	/* signs exports (FORMAT.minisig),
					 * the registry's current key;
					 * NULL: none are signed */
	int		 no_export_cache; /* make every download afresh,
					 * keep none (TR_APP_EXPORT_NOCACHE) */
	int		 no_stored_qa;	/* the product page's numbers from
					 * a QA run each time, never from
					 * the stored run */
};

/* Fill o with the defaults: 127.0.0.1:8080, 4 threads, 64 MiB, 30 s
 * idle, 32 connections per address, 10 s per head, 300 s per body,
 * stdout and stderr. */
void	tr_server_opts_init(struct tr_server_opts *o);

/* Check the registry, start the server, print where it listens to
 * o->announce (flushed) and serve until SIGINT or SIGTERM, then stop:
 * requests in progress are finished, connections closed, the database
 * connections closed.  The calling thread's signal mask is changed
 * (SIGINT, SIGTERM, SIGPIPE blocked).  Returns 0 after a clean stop,
 * or an error (bad options TR_EUSAGE, a registry that cannot be opened,
 * an address that cannot be bound TR_EIO). */
int	tr_server_run(const struct tr_server_opts *o, struct tr_err *err);

/* The server as a plugin: server/ is built as transreg-serve.so, not
 * into the program, and linked with libmicrohttpd; 'transreg serve'
 * loads it (common/plugin.h) and finds tr_server_opts_init and
 * tr_server_run in it by name.  The plugin calls the library in the
 * program, which exports the functions the plugin uses (the Makefile
 * lists them), so the two must come from one build: the plugin's
 * interface number holds the size of struct tr_server_opts, and its
 * build (TR_BUILD_ID, app/export.c) must be the program's. */
#define TR_SERVER_PLUGIN_FILE	"transreg-serve.so"
#define TR_SERVER_PLUGIN_ABI	((int)(2000000 + \
    sizeof(struct tr_server_opts)))
int	tr_server_plugin_abi(void);
const char *tr_server_plugin_build(void);

#endif
