/* curl_plugin.c - transreg-curl.so: HTTP GET through libcurl for 'mirror
 * pull' (curl_plugin.h).  Built as a plugin, not into the program. */
#include <stdio.h>

#include <curl/curl.h>

#include "cli/curl_plugin.h"

int
tr_curl_plugin_abi(void)
{
	return TR_CURL_PLUGIN_ABI;
}

void *
tr_curl_plugin_open(void)
{
	CURL *c;

	if (curl_global_init(CURL_GLOBAL_DEFAULT) != 0)
		return NULL;
	if ((c = curl_easy_init()) == NULL)
		curl_global_cleanup();
	return c;
}

void
tr_curl_plugin_close(void *h)
{
	if (h == NULL)
		return;
	curl_easy_cleanup(h);
	curl_global_cleanup();
}

int
tr_curl_plugin_get(void *h, const char *url, tr_curl_plugin_cb *body,
    tr_curl_plugin_cb *header, void *arg, long *status, char *msg,
    size_t msglen)
{
	CURL *c = h;
	CURLcode cc;

	*status = 0;
	curl_easy_reset(c);
	curl_easy_setopt(c, CURLOPT_URL, url);
	curl_easy_setopt(c, CURLOPT_PROTOCOLS_STR, "http,https");
	curl_easy_setopt(c, CURLOPT_FOLLOWLOCATION, 0L);
	curl_easy_setopt(c, CURLOPT_CONNECTTIMEOUT, 10L);
	curl_easy_setopt(c, CURLOPT_TIMEOUT, 120L);
	curl_easy_setopt(c, CURLOPT_NOSIGNAL, 1L);
	curl_easy_setopt(c, CURLOPT_USERAGENT, "transreg-mirror");
	curl_easy_setopt(c, CURLOPT_WRITEFUNCTION, body);
	curl_easy_setopt(c, CURLOPT_WRITEDATA, arg);
	curl_easy_setopt(c, CURLOPT_HEADERFUNCTION, header);
	curl_easy_setopt(c, CURLOPT_HEADERDATA, arg);
	if ((cc = curl_easy_perform(c)) != CURLE_OK) {
		snprintf(msg, msglen, "%s", curl_easy_strerror(cc));
		return cc == CURLE_WRITE_ERROR ? -2 : -1;
	}
	curl_easy_getinfo(c, CURLINFO_RESPONSE_CODE, status);
	return 0;
}
