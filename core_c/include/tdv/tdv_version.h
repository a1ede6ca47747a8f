/*
 * tdv_version.h -- which tdv produced an output: every output file records
 * the revision (DESIGN §6), `tdv --version` prints both.
 */
#ifndef TDV_VERSION_H
#define TDV_VERSION_H

/** The version of tdv ("0.1.0", the project version of CMakeLists.txt). */
const char *tdv_version(void);

/** The git revision the library was built from ("git describe --always
 *  --dirty --abbrev=12", taken at every build, so a tree with uncommitted
 *  changes says "<rev>-dirty"), or "unknown" outside a checkout. */
const char *tdv_revision(void);

#endif /* TDV_VERSION_H */
