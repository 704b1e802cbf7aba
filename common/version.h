/* version.h - the transreg version, named in every export. */
#ifndef TR_COMMON_VERSION_H
#define TR_COMMON_VERSION_H

#define TR_VERSION	"0.1.0"

#endif
