/* curl_plugin.h - the entry points of transreg-curl.so, the libcurl
 * plugin (cli/curl_plugin.c) that 'mirror pull' (cli/cmd_mirror.c) loads
 * with common/plugin.h: libcurl and the libraries it brings (TLS, HTTP/2,
 * SSH, LDAP, Kerberos, ...) would otherwise cost every command's
 * start-up.  Plain C types only: the plugin calls nothing of transreg. */
#ifndef TR_CLI_CURL_PLUGIN_H
#define TR_CLI_CURL_PLUGIN_H

#include <stddef.h>

#define TR_CURL_PLUGIN_FILE	"transreg-curl.so"
#define TR_CURL_PLUGIN_ABI	1	/* bumped when a signature changes */

/* As libcurl's CURLOPT_WRITEFUNCTION and CURLOPT_HEADERFUNCTION: n * size
 * to go on, anything else to stop the transfer. */
typedef size_t	tr_curl_plugin_cb(char *p, size_t size, size_t n, void *arg);

/* TR_CURL_PLUGIN_ABI of the plugin. */
int	tr_curl_plugin_abi(void);

/* libcurl initialised and one easy handle, freed with
 * tr_curl_plugin_close; NULL when libcurl cannot be initialised. */
void	*tr_curl_plugin_open(void);
void	 tr_curl_plugin_close(void *h);	/* NULL is a no-op */

/* GET url (http or https only, no redirects, 10 s to connect, 120 s in
 * all) with the body and each header line given to the callbacks, arg
 * to both.  0 and the HTTP status in *status; -1 when the transfer
 * failed, -2 when a callback stopped it, both with libcurl's message in
 * msg. */
int	tr_curl_plugin_get(void *h, const char *url, tr_curl_plugin_cb *body,
	    tr_curl_plugin_cb *header, void *arg, long *status, char *msg,
	    size_t msglen);

#endif
