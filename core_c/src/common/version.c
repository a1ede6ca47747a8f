/* version.c -- the version of tdv (CMake's project version) and the git
 * revision of the build (revision.c, generated at every build). */
#include "tdv/tdv_version.h"

#ifndef TDV_VERSION_TEXT
#define TDV_VERSION_TEXT "unknown"
#endif

/* Defined in the generated revision.c. */
extern const char tdvi_revision_text[];

const char *tdv_version(void) { return TDV_VERSION_TEXT; }

const char *tdv_revision(void) { return tdvi_revision_text; }
