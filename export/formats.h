/* formats.h - every export format: TR_EXPORT_FORMAT(name, version,
 * summary, writer) rows, expanded by export.c into tr_export_formats[];
 * the writers are declared above them.  Add a format by adding its
 * writer file, its declaration and one row. */
#ifndef TR_EXPORT_FORMATS_H
#define TR_EXPORT_FORMATS_H
#include "export/export.h"

/* -- declarations -- */

#endif

#ifdef TR_EXPORT_FORMAT
/* -- rows -- */
#endif
