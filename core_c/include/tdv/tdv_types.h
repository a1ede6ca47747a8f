/*
 * tdv_types.h -- ids, counts and small value types shared by every module.
 */
#ifndef TDV_TYPES_H
#define TDV_TYPES_H

#include <stdint.h>

/** Ids and counts of vertices, edges, half-edges and faces. */
typedef int32_t tdv_idx;

/** "No such element": the face of a boundary half-edge, a missing id. */
#define TDV_NONE ((tdv_idx)-1)

/** A point or vector of the plane. */
typedef struct tdv_vec2 {
  double x, y;
} tdv_vec2;

#endif /* TDV_TYPES_H */
