/*
 * tdv_version.h -- which tdv produced an output: every output file records
 * it (DESIGN §6).
 */
#ifndef TDV_VERSION_H
#define TDV_VERSION_H

/** The git revision the library was built from ("git describe --always
 *  --dirty"), or "unknown" outside a checkout. */
const char *tdv_revision(void);

#endif /* TDV_VERSION_H */
