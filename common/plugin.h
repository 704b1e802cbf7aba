/* plugin.h - finding and loading transreg's plugins: the shared objects
 * that keep a heavy library (OpenImageIO, libpq, libcurl) out of every
 * command that does not use it.  A plugin FILE is looked for next to the
 * running program (the build tree), then in ../lib/transreg/ beside the
 * program's directory (an installed tree, wherever it was moved), then
 * at the path 'make install' gives it; it is loaded with RTLD_NOW |
 * RTLD_LOCAL | RTLD_NODELETE (a later dlopen of the same path finds the
 * loaded one again, so nothing is cached here) and its interface number
 * checked.  Nothing here holds state. */
#ifndef TR_COMMON_PLUGIN_H
#define TR_COMMON_PLUGIN_H

#include <stddef.h>

#include "common/err.h"

#define TR_PLUGIN_PATH_MAX	4224	/* a candidate path, with its NUL */

/* The i-th place (from 0) where FILE is looked for, into buf: next to the
 * program, ../lib/transreg/ beside it, then installed (NULL: no
 * installed path).  Returns 0, 1 when the i-th place cannot be named
 * (skip it), or -1 when there is no i-th place. */
int	tr_plugin_candidate(const char *file, const char *installed, int i,
	    char *buf, size_t len);

/* Load FILE from the first place it is found, check that abi_sym (a
 * function of no arguments returning int) returns abi, and give the
 * handle in *dl (dlclose it when done; the plugin stays loaded) and,
 * when path is not NULL, the path it was loaded from (also when its
 * interface is not this one; "" when nothing could be loaded).  Fails with
 * TR_ENOTFOUND "WHAT: cannot load FILE (why)" when no place has a
 * loadable FILE (why: the loader's message for the first place), or
 * "WHAT: FILE is not a plugin of this transreg (interface N expected)". */
int	tr_plugin_open(const char *what, const char *file,
	    const char *installed, const char *abi_sym, int abi, void **dl,
	    char *path, size_t pathlen, struct tr_err *err);

/* dlsym(dl, name) as a function pointer into *fn (a pointer to the
 * function pointer); -1 when the plugin has no such symbol. */
int	tr_plugin_sym(void *dl, const char *name, void *fn);

#endif
