/* banned.h - the C library functions transreg does not call, made a
 * compile error.  Force-included in every C file (the Makefile's
 * -include tools/banned.h, tests/fuzz/run.sh likewise), not installed.
 *
 * atof, atoi: no error reporting (common/num.h parses numbers strictly);
 * sprintf, strcpy, strcat: no bound (snprintf, memcpy with a length,
 * common/buf.h); strtok: hidden state, not thread-safe; sscanf: no
 * overflow detection.  A call expands to an undeclared identifier that
 * names the function: "sorry_sprintf_is_banned".
 *
 * The headers that declare them come first, so that their declarations
 * are read before the macros exist.
 */
#ifndef TR_BANNED_H
#define TR_BANNED_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define TR_BANNED(name) sorry_##name##_is_banned

#undef atof
#define atof(...) TR_BANNED(atof)
#undef atoi
#define atoi(...) TR_BANNED(atoi)
#undef sprintf
#define sprintf(...) TR_BANNED(sprintf)
#undef strcpy
#define strcpy(...) TR_BANNED(strcpy)
#undef strcat
#define strcat(...) TR_BANNED(strcat)
#undef strtok
#define strtok(...) TR_BANNED(strtok)
#undef sscanf
#define sscanf(...) TR_BANNED(sscanf)

#endif
