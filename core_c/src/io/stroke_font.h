/*
 * stroke_font.h -- what the cairo pictures (render.c, plot.c) share: a
 * built-in stroke font, so that no system font is loaded and a picture is
 * the same on every machine, and cairo's status as a tdv_status.
 * Internal to src/io.
 */
#ifndef TDV_STROKE_FONT_H
#define TDV_STROKE_FONT_H

#include <cairo.h>

#include "tdv/tdv_status.h"

/** Advance of one character in units of the cap height (12 grid units of
 *  a cap height of 12). */
#define TDVI_FONT_ADVANCE 1.0

/** Text s with its baseline starting at pixel (x, y), cap height `cap`
 *  pixels, in the current source colour; characters ASCII letters, digits,
 *  blank and ". , - + = ( ) / : _ % * < > [ ] ^"; any other is an empty box. */
void tdvi_draw_text(cairo_t *cr, double x, double y, double cap, const char *s);

/** Width in pixels of s drawn at cap height cap. */
double tdvi_text_width(double cap, const char *s);

/** TDV_OK for success, TDV_ENOMEM for cairo's out of memory, else TDV_EIO
 *  naming "<module> <path>" and cairo's message. */
tdv_status tdvi_from_cairo(cairo_status_t cs, const char *module, const char *path,
                           tdv_err *err);

#endif /* TDV_STROKE_FONT_H */
