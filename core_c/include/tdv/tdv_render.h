/*
 * tdv_render.h -- PNG pictures of the tissue (cairo): the cell tiling
 * coloured by the anisotropy q, with the tension triangulation drawn over
 * it in thin lines, a colour bar and a title.
 *
 * The cells are the Voronoi polygons of the interior vertices (the
 * circumcentres cc of the faces around each, tdv_voronoi.h); boundary
 * vertices are not cells and get no polygon.  A cell's colour is the mean
 * q of its faces, mapped through viridis (perceptually uniform, readable
 * in grey and by colour-blind readers).  The world y axis points up in
 * the image.  Drawing is a function of the inputs only: the same mesh and
 * values give the same bytes (with the same cairo).  Text uses a built-in
 * stroke font (ASCII letters, digits and the signs src/io/stroke_font.h
 * lists; other characters show as a box), so no system font is loaded and
 * a picture does not depend on the fonts a machine has.
 */
#ifndef TDV_RENDER_H
#define TDV_RENDER_H

#include "tdv_mesh.h"
#include "tdv_status.h"

typedef struct tdv_render_opts {
  int width;           /* image width in pixels, [64, 16384]; default 1200.
                          The height follows the aspect of the patch, at
                          most 2 width (a taller patch is drawn smaller). */
  int margin;          /* pixels around the drawing, [0, width/8]; default 40 */
  double q_min, q_max; /* ends of the colour scale, q_min < q_max; default
                          0 and 1 (the range of q); values outside are
                          drawn in the end colours */
  double line_width;   /* triangulation lines in pixels, (0, 20]; default 1 */
  const char *title;   /* one line of text above the drawing, or NULL */
} tdv_render_opts;

/** The defaults above (no title). */
tdv_render_opts tdv_render_opts_default(void);

/** Where the world lands in the image: pixel (px, py) of the world point
 *  (x, y) is px = x0 + scale x, py = y0 - scale y (pixel centres at
 *  half-integers, row 0 at the top). */
typedef struct tdv_render_frame {
  int width, height; /* image size in pixels */
  double scale;      /* pixels per unit length */
  double x0, y0;     /* pixel position of the world origin */
} tdv_render_frame;

/** The layout tdv_render_cells_png uses: the bounding box of the vertices
 *  and of the cell vertices of interior cells, fitted to the plot area
 *  (width minus margins and the colour bar on the right; a title band of
 *  48 pixels on top) and centred in it.  Errors: TDV_EINVAL (NULL, options
 *  out of range), TDV_ERANGE (a non-finite position or cell vertex, named),
 *  TDV_EDEGEN (a box of zero width or height).  O(nv + nf). */
tdv_status tdv_render_layout(const tdv_mesh *m, const double *cc /* [2nf] */,
                             const tdv_render_opts *o, tdv_render_frame *fr,
                             tdv_err *err);

/** Viridis at t (clamped to [0, 1]) into rgb[3] in [0, 1]: linear
 *  interpolation between 11 samples of matplotlib's table at t = k/10, so
 *  t = k/10 gives the sample exactly (t = 0: #440154, 0.5: #21918c,
 *  1: #fde725). */
void tdv_render_viridis(double t, double rgb[3]);

/** Draw the cells of m (cell vertices cc[2 nf]) coloured by the mean of
 *  face_q[nf] over each cell's faces, the triangulation over them, the
 *  colour bar and o->title (NULL o: defaults), and write a PNG to path.
 *  Background white.  Errors: those of tdv_render_layout, TDV_EINVAL (a
 *  NULL path or face_q), TDV_ERANGE (a
 *  non-finite q, named), TDV_ENOMEM, TDV_EIO (cairo could not write the
 *  file, e.g. a missing folder).  O(nv + ne) plus the pixels. */
tdv_status tdv_render_cells_png(const char *path, const tdv_mesh *m,
                                const double *cc /* [2nf] */,
                                const double *face_q /* [nf] */,
                                const tdv_render_opts *o, tdv_err *err);

#endif /* TDV_RENDER_H */
