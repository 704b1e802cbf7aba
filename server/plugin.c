/* plugin.c - what makes server/ the plugin transreg-serve.so: its
 * interface number and build (server.h, "The server as a plugin").
 * libmicrohttpd, and the TLS libraries it brings, cost a few
 * milliseconds of every process's start-up that loads them; only
 * 'transreg serve' does, by loading this plugin (cli/cmd_serve.c). */
#include "build_id.h"
#include "server/server.h"

int
tr_server_plugin_abi(void)
{
	return TR_SERVER_PLUGIN_ABI;
}

const char *
tr_server_plugin_build(void)
{
	return TR_BUILD_ID;
}
