/* version.c -- the build's git revision (set by CMake at configure time). */
#include "tdv/tdv_version.h"

#ifndef TDV_GIT_REVISION
#define TDV_GIT_REVISION "unknown"
#endif

const char *tdv_revision(void) { return TDV_GIT_REVISION; }
