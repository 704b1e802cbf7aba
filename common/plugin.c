/* plugin.c - finding and loading transreg's plugins (plugin.h). */
#include <dlfcn.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "common/plugin.h"

/* The directory of the running program into dir (no trailing '/'). */
static int
exe_dir(char *dir, size_t len)
{
	ssize_t n = readlink("/proc/self/exe", dir, len - 1);
	char *slash;

	if (n <= 0)
		return -1;
	dir[n] = '\0';
	if ((slash = strrchr(dir, '/')) == NULL)
		return -1;
	*slash = '\0';
	return 0;
}

int
tr_plugin_candidate(const char *file, const char *installed, int i,
    char *buf, size_t len)
{
	char dir[TR_PLUGIN_PATH_MAX - 64];
	int n;

	switch (i) {
	case 0:
	case 1:
		if (exe_dir(dir, sizeof(dir)) < 0)
			return 1;
		n = snprintf(buf, len, i == 0 ? "%s/%s" :
		    "%s/../lib/transreg/%s", dir, file);
		return n > 0 && (size_t)n < len ? 0 : 1;
	case 2:
		if (installed == NULL)
			return 1;
		n = snprintf(buf, len, "%s", installed);
		return n > 0 && (size_t)n < len ? 0 : 1;
	default:
		return -1;
	}
}

int
tr_plugin_sym(void *dl, const char *name, void *fn)
{
	void *sym = dlsym(dl, name);

	if (sym == NULL)
		return -1;
	memcpy(fn, &sym, sizeof(sym));
	return 0;
}

int
tr_plugin_open(const char *what, const char *file, const char *installed,
    const char *abi_sym, int abi, void **dl, char *path, size_t pathlen,
    struct tr_err *err)
{
	char cand[TR_PLUGIN_PATH_MAX], why[512] = "";
	int (*abi_fn)(void);
	const char *e;
	int i, rc;

	*dl = NULL;
	if (path != NULL && pathlen > 0)
		path[0] = '\0';
	for (i = 0; *dl == NULL &&
	    (rc = tr_plugin_candidate(file, installed, i, cand,
	    sizeof(cand))) >= 0; i++) {
		if (rc > 0)
			continue;
		*dl = dlopen(cand, RTLD_NOW | RTLD_LOCAL | RTLD_NODELETE);
		if (*dl == NULL && (e = dlerror()) != NULL && why[0] == '\0')
			snprintf(why, sizeof(why), "%s", e);
	}
	if (*dl == NULL)
		return tr_err_set(err, TR_ENOTFOUND, "%s: cannot load %s (%s)",
		    what, file, why[0] ? why : "not found");
	if (path != NULL)
		snprintf(path, pathlen, "%s", cand);
	if (tr_plugin_sym(*dl, abi_sym, &abi_fn) < 0 || abi_fn() != abi) {
		dlclose(*dl);
		*dl = NULL;
		return tr_err_set(err, TR_ENOTFOUND, "%s: %s is not a plugin "
		    "of this transreg (interface %d expected)", what, file,
		    abi);
	}
	return 0;
}
